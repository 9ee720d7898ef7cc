#pragma once
// The relay algorithms by name, as experiment files and command lines spell them.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uavrelay::sim {

enum class Algorithm {
  kCenterOfMass,  ///< baseline: the relay sits at the centroid of the estimates
  kSingleHop,     ///< eq. 25
  kNearestPoint,  ///< eq. 30
  kMidpoint,      ///< eq. 34
  kHybrid,        ///< single-hop while its optimum is positive, else midpoint
  kBridge,        ///< ours: multi-hop probability + anticipating minimax bridge (docs/planner-bridge.md)
};

[[nodiscard]] std::string_view to_string(Algorithm a);
/// nullopt for an unknown name.
[[nodiscard]] std::optional<Algorithm> parse_algorithm(std::string_view name);
/// Every name, in the enum's order.
[[nodiscard]] const std::vector<std::string>& algorithm_names();
/// Only single-hop is judged against the single-hop bound (relative connectivity =
/// star-connected / star-feasible time); every other algorithm, the baseline
/// included, against the multi-hop bound (graph-connected / graph-feasible).
[[nodiscard]] bool scored_single_hop(Algorithm a);

}  // namespace uavrelay::sim
