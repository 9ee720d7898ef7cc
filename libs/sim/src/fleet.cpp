#include "uavrelay/sim/fleet.hpp"

#include <algorithm>

#include "uavrelay/network/disk_graph.hpp"
#include "uavrelay/network/relay_bounds.hpp"

namespace uavrelay::sim {

std::string_view to_string(Coordination c) {
  switch (c) {
    case Coordination::kSequential: return "sequential";
    case Coordination::kJoint: return "joint";
  }
  return "?";
}

std::string relay_namespace(int k, int count) { return count <= 1 ? std::string("relay") : "relay" + std::to_string(k); }

std::vector<std::string> relay_names(int count) {
  std::vector<std::string> names;
  for (int k = 1; k <= std::max(count, 1); ++k) names.push_back(relay_namespace(k, count));
  return names;
}

std::vector<PeerPlan> peers_for(std::size_t self, std::int64_t step, std::span<const AnnouncedPlan> board) {
  std::vector<PeerPlan> out;
  for (std::size_t j = 0; j < board.size(); ++j) {
    const AnnouncedPlan& b = board[j];
    if (j == self || !b.alive || b.step < 0 || b.positions_m.empty() || b.step > step) continue;
    const auto age = static_cast<std::size_t>(step - b.step);
    if (age >= b.positions_m.size()) continue;  // older than its horizon: not a plan any more
    out.push_back(
        PeerPlan{std::vector<Vec2>(b.positions_m.begin() + static_cast<std::ptrdiff_t>(age), b.positions_m.end())});
  }
  return out;
}

AnnouncedPlan announce(const RelayStep& s, std::int64_t step) {
  AnnouncedPlan a;
  a.step = step;
  if (s.plan) {
    for (const auto& w : s.plan->waypoints) a.positions_m.push_back(w.position_m);
  } else {
    a.positions_m.push_back(s.next.position_m);
  }
  return a;
}

StepScore score_fleet(std::span<const Vec2> relays_m, std::span<const Vec2> trackers_m, double range_m) {
  if (relays_m.size() == 1) return score_step(relays_m.front(), trackers_m, range_m);
  StepScore s;
  std::vector<Vec2> all(relays_m.begin(), relays_m.end());
  all.insert(all.end(), trackers_m.begin(), trackers_m.end());
  if (relays_m.empty()) {
    s.graph_connected = network::disk_graph_connected(trackers_m, range_m);
    s.graph_feasible = s.graph_connected;
    return s;
  }
  const double r2 = range_m * range_m;
  const bool every_tracker_hears_a_relay = std::all_of(trackers_m.begin(), trackers_m.end(), [&](const Vec2& t) {
    return std::any_of(relays_m.begin(), relays_m.end(), [&](const Vec2& r) { return (t - r).squaredNorm() <= r2; });
  });
  s.star_connected = every_tracker_hears_a_relay && network::disk_graph_connected(relays_m, range_m);
  s.graph_connected = s.star_connected || network::disk_graph_connected(all, range_m);
  s.graph_feasible = s.graph_connected || network::relays_feasible(trackers_m, range_m, static_cast<int>(relays_m.size()));
  s.star_feasible = s.star_connected || s.graph_feasible;
  return s;
}

}  // namespace uavrelay::sim
