#pragma once
// Scoring of one step (paper-notes §11-12): is the network connected, and could any
// relay position have connected it (the Section VI bound)?
#include <Eigen/Core>
#include <span>

namespace uavrelay::sim {

struct StepScore {
  bool star_connected = false;   ///< every tracker within R of the relay
  bool graph_connected = false;  ///< disk graph of relay + trackers connected
  bool star_feasible = false;    ///< some relay position makes the star connected
  bool graph_feasible = false;   ///< some relay position makes the graph connected
};

[[nodiscard]] StepScore score_step(const Eigen::Vector2d& relay_m,
                                   std::span<const Eigen::Vector2d> trackers_m, double range_m);

}  // namespace uavrelay::sim
