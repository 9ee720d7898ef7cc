#pragma once
// One assembled step (mission::ViewStep) as the viewer draws it (viewing::StepView),
// each live relay's plan from where it is: the live view and the replay of a mission
// recording draw the same steps the same way.
#include <string>
#include <vector>

#include "uavrelay/mission/viewer_node.hpp"
#include "uavrelay/viewing/recording.hpp"
#include "uavrelay/viewing/scene.hpp"

namespace uavrelay::services {

inline viewing::StepView draw_step(const mission::ViewStep& s, const std::vector<std::uint32_t>& roster, double range_m,
                                   const std::vector<std::string>& relays) {
  viewing::StepView v = viewing::step_view(s.row, roster, range_m);
  v.step = s.step;
  v.relay_alive = s.relay_alive;
  for (std::size_t i = 0; i < v.trackers.size(); ++i) v.trackers[i].truth_known = s.truth_known[i];
  for (std::size_t r = 0; r < s.plans.size() && r < relays.size(); ++r) {  // each relay's plan from where it is
    if (!s.plans[r] || s.plans[r]->positions_m.empty()) continue;
    if (r == 0 ? !v.relay_alive : !v.more_relays[r - 1].alive) continue;  // (a dead relay flies no plan)
    const viewing::Vec2 from = r == 0 ? v.relay_m : v.more_relays[r - 1].position_m;
    viewing::Trail plan{relays[r], {from}, true};
    for (const auto& w : s.plans[r]->positions_m) plan.points_m.push_back(w);
    v.plans.push_back(std::move(plan));
  }
  return v;
}

/// Each UAV's foxglove.LocationFix of the step, keyed "fix:<uav>" (relay 1 is `relay1`,
/// "relay" when it is the only one).
inline std::vector<std::pair<std::string, std::string>> fixes(const viewing::StepView& v, const std::string& relay1,
                                                              const autopilot::LocalProjection& globe, double up_m) {
  std::vector<std::pair<std::string, std::string>> out;
  out.emplace_back("fix:" + relay1, viewing::location_fix_json(v.t_s, relay1, globe, v.relay_m, up_m));
  for (const auto& r : v.more_relays) out.emplace_back("fix:" + r.name, viewing::location_fix_json(v.t_s, r.name, globe, r.position_m, up_m));
  for (const auto& t : v.trackers) {
    const std::string n = "tracker" + std::to_string(t.id);
    out.emplace_back("fix:" + n, viewing::location_fix_json(v.t_s, n, globe, t.truth_m, up_m));
  }
  return out;
}

}  // namespace uavrelay::services
