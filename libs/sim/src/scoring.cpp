#include "uavrelay/sim/scoring.hpp"

#include <vector>

#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/disk_graph.hpp"

namespace uavrelay::sim {

StepScore score_step(const Eigen::Vector2d& relay_m, std::span<const Eigen::Vector2d> trackers_m,
                     double range_m) {
  StepScore s;
  s.star_connected = network::star_connected(relay_m, trackers_m, range_m);
  std::vector<Eigen::Vector2d> all;
  all.reserve(trackers_m.size() + 1);
  all.push_back(relay_m);
  all.insert(all.end(), trackers_m.begin(), trackers_m.end());
  s.graph_connected = s.star_connected || network::disk_graph_connected(all, range_m);
  s.star_feasible = s.star_connected || network::single_hop_feasible(trackers_m, range_m);
  s.graph_feasible = s.graph_connected || network::multi_hop_feasible(trackers_m, range_m);
  return s;
}

}  // namespace uavrelay::sim
