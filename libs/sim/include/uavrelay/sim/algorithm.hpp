#pragma once
// A relay algorithm, by its registered name (planning::algorithms(): one file per
// algorithm in libs/planning/src/algorithms). The paper's algorithms and ours have
// named constants; any other registered one is reached through parse_algorithm().
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uavrelay/planning/algorithms.hpp"

namespace uavrelay::sim {

class Algorithm {
 public:
  static const Algorithm kCenterOfMass;  ///< baseline: the relay sits at the centroid of the estimates
  static const Algorithm kSingleHop;     ///< eq. 25
  static const Algorithm kNearestPoint;  ///< eq. 30
  static const Algorithm kMidpoint;      ///< eq. 34
  static const Algorithm kHybrid;        ///< single-hop while its optimum is positive, else midpoint
  static const Algorithm kBridge;        ///< ours: multi-hop probability + anticipating minimax bridge (docs/planner-bridge.md)

  /// The registered entry (throws std::logic_error for a constant whose file is gone).
  [[nodiscard]] const planning::AlgorithmEntry& entry() const;
  [[nodiscard]] const planning::AlgorithmInfo& info() const { return entry().info; }
  [[nodiscard]] std::string_view name() const { return name_; }
  friend bool operator==(const Algorithm& a, const Algorithm& b) { return a.name_ == b.name_; }

 private:
  friend std::optional<Algorithm> parse_algorithm(std::string_view name);
  constexpr explicit Algorithm(std::string_view name) : name_(name) {}
  std::string_view name_;  ///< a literal, or the registry's own (lives as long as the program)
};

inline constexpr Algorithm Algorithm::kCenterOfMass{"center-of-mass"};
inline constexpr Algorithm Algorithm::kSingleHop{"single-hop"};
inline constexpr Algorithm Algorithm::kNearestPoint{"nearest-point"};
inline constexpr Algorithm Algorithm::kMidpoint{"midpoint"};
inline constexpr Algorithm Algorithm::kHybrid{"hybrid"};
inline constexpr Algorithm Algorithm::kBridge{"bridge"};

[[nodiscard]] inline std::string_view to_string(const Algorithm& a) { return a.name(); }
/// nullopt for a name that is not registered.
[[nodiscard]] std::optional<Algorithm> parse_algorithm(std::string_view name);
/// Every registered name, in table order (AlgorithmInfo::order).
[[nodiscard]] const std::vector<std::string>& algorithm_names();
/// The paper's algorithms, in table order: the default experiment grid.
[[nodiscard]] std::vector<Algorithm> paper_algorithms();
/// Only single-hop is judged against the single-hop bound (relative connectivity =
/// star-connected / star-feasible time); every other algorithm, the baseline
/// included, against the multi-hop bound (graph-connected / graph-feasible).
[[nodiscard]] inline bool scored_single_hop(const Algorithm& a) { return a.info().scored_single_hop; }

}  // namespace uavrelay::sim
