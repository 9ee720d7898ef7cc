#include "uavrelay/network/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uavrelay/network/disk_graph.hpp"

namespace uavrelay::network {
namespace {

void check_range(double range_m) {
  if (!std::isfinite(range_m) || range_m < 0.0) {
    throw std::invalid_argument("bounds: range_m must be finite and >= 0");
  }
}

bool within(const Vec2& q, const Vec2& p, double reach_m) {
  return (q - p).squaredNorm() <= reach_m * reach_m;
}

}  // namespace

std::vector<Vec2> feasibility_candidates(std::span<const Vec2> trackers, double range_m) {
  check_range(range_m);
  std::vector<Vec2> out(trackers.begin(), trackers.end());
  for (std::size_t a = 0; a < trackers.size(); ++a) {
    for (std::size_t b = a + 1; b < trackers.size(); ++b) {
      const Vec2 delta = trackers[b] - trackers[a];
      const double d = delta.norm();
      if (d == 0.0 || d > 2.0 * range_m * (1.0 + kFeasibilityRelTol)) continue;
      // Equal radii: the intersections lie on the perpendicular bisector.
      const double h = std::sqrt(std::max(0.0, range_m * range_m - 0.25 * d * d));
      const Vec2 mid = trackers[a] + 0.5 * delta;
      const Vec2 normal(-delta.y() / d, delta.x() / d);
      out.push_back(mid + h * normal);
      if (h > 0.0) out.push_back(mid - h * normal);
    }
  }
  return out;
}

bool find_single_hop_point(std::span<const Vec2> trackers, double range_m, Vec2& out) {
  check_range(range_m);
  if (trackers.empty()) {
    out = Vec2::Zero();
    return true;
  }
  const double reach = range_m * (1.0 + kFeasibilityRelTol);
  for (const Vec2& q : feasibility_candidates(trackers, range_m)) {
    bool all = true;
    for (const Vec2& p : trackers) {
      if (!within(q, p, reach)) {
        all = false;
        break;
      }
    }
    if (all) {
      out = q;
      return true;
    }
  }
  return false;
}

bool find_multi_hop_point(std::span<const Vec2> trackers, double range_m, Vec2& out) {
  check_range(range_m);
  if (trackers.empty()) {
    out = Vec2::Zero();
    return true;
  }
  const std::vector<int> label = disk_graph_components(trackers, range_m);
  int components = 0;
  for (int l : label) components = std::max(components, l + 1);
  if (components == 1) {
    out = trackers[0];  // already connected: any point within R of a tracker
    return true;
  }
  const double reach = range_m * (1.0 + kFeasibilityRelTol);
  std::vector<char> hit(static_cast<std::size_t>(components));
  for (const Vec2& q : feasibility_candidates(trackers, range_m)) {
    std::fill(hit.begin(), hit.end(), 0);
    int covered = 0;
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      auto& h = hit[static_cast<std::size_t>(label[i])];
      if (!h && within(q, trackers[i], reach)) {
        h = 1;
        ++covered;
      }
    }
    if (covered == components) {
      out = q;
      return true;
    }
  }
  return false;
}

bool single_hop_feasible(std::span<const Vec2> trackers, double range_m) {
  Vec2 q;
  return find_single_hop_point(trackers, range_m, q);
}

bool multi_hop_feasible(std::span<const Vec2> trackers, double range_m) {
  Vec2 q;
  return find_multi_hop_point(trackers, range_m, q);
}

LifetimeBound lifetime_bound(const std::vector<std::vector<Vec2>>& positions, double range_m) {
  LifetimeBound out;
  for (const auto& step : positions) {
    ++out.steps;
    // A star is a connected tree, so single-hop feasibility implies multi-hop.
    if (single_hop_feasible(step, range_m)) {
      ++out.single_hop_feasible_steps;
      ++out.multi_hop_feasible_steps;
    } else if (multi_hop_feasible(step, range_m)) {
      ++out.multi_hop_feasible_steps;
    }
  }
  return out;
}

}  // namespace uavrelay::network
