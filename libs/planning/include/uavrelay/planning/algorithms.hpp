#pragma once
// The relay algorithms, registered by name. Each is one file in
// libs/planning/src/algorithms/: <stem>.cpp defines
//   UAVRELAY_ALGORITHM(<stem>) { return AlgorithmEntry{...}; }
// and the build registers every file there (libs/planning/CMakeLists.txt generates
// the list, so a static library cannot drop an entry and nothing else is edited).
// Experiment files, command lines, the services and the tables then know it by its
// name. docs/architecture.md, "Adding a planner".
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "uavrelay/mobility/relay.hpp"
#include "uavrelay/planning/objectives.hpp"
#include "uavrelay/planning/planner.hpp"

namespace uavrelay::planning {

/// Plans one step of the relay (receding horizon: the caller flies the first move
/// and asks again next step). One instance serves one relay on one thread; it may keep
/// scratch state between calls.
class RelayPlanner {
 public:
  virtual ~RelayPlanner() = default;
  /// `settings` are the ones the planner was made with, plus the step's stop rule.
  [[nodiscard]] virtual PlanResult plan(const mobility::RelayState& start, const HorizonPrediction& prediction,
                                        const PlannerSettings& settings) = 0;
};

/// What an algorithm is and what it asks of its caller.
struct AlgorithmInfo {
  std::string_view name;     ///< as experiment files and command lines spell it
  std::string_view summary;  ///< one line, for --help and the docs
  /// Its place in tables and lists (lower first); the paper's algorithms come first,
  /// in the paper's order.
  int order = 0;
  bool paper = false;      ///< one of the paper's (the default experiment grid)
  bool centroid = false;   ///< places the relay at the centroid of the estimates each step: plans nothing
  bool multi_hop = false;  ///< plans with eq. 28's exact connectivity probability (a tracker limit)
  /// Judged against the single-hop bound (star-connected / star-feasible time); every
  /// other algorithm against the multi-hop bound.
  bool scored_single_hop = false;
  bool lookahead = false;   ///< wants HorizonPrediction::lookahead_centers_m
  bool covariance = false;  ///< wants HorizonPrediction::position_sigma_m and sample_age_s
};

struct AlgorithmEntry {
  AlgorithmInfo info;
  /// A planner for settings like `settings` (factories read what shapes their
  /// objectives, such as single_hop_aggregation). Empty for a centroid rule.
  std::function<std::unique_ptr<RelayPlanner>(const PlannerSettings& settings)> make;
};

/// Every registered algorithm, by AlgorithmInfo::order (then name). Checked once: names
/// unique and non-empty, a planner for every algorithm that is not a centroid rule.
[[nodiscard]] const std::vector<AlgorithmEntry>& algorithms();
/// nullptr for a name that is not registered.
[[nodiscard]] const AlgorithmEntry* find_algorithm(std::string_view name);

/// The planner of most algorithms: plan() on one objective. `single_hop` marks plans
/// that maximise the single-hop stage (PlanResult::single_hop).
class ObjectivePlanner final : public RelayPlanner {
 public:
  explicit ObjectivePlanner(std::unique_ptr<Objective> objective, bool single_hop = false)
      : objective_(std::move(objective)), single_hop_(single_hop) {}
  PlanResult plan(const mobility::RelayState& start, const HorizonPrediction& prediction,
                  const PlannerSettings& settings) override {
    PlanResult r = planning::plan(start, *objective_, prediction, settings);
    r.single_hop = single_hop_;
    return r;
  }

 private:
  std::unique_ptr<Objective> objective_;
  bool single_hop_;
};

}  // namespace uavrelay::planning

/// Defines the registration function of the algorithm in
/// libs/planning/src/algorithms/<stem>.cpp; `stem` must be that file's name.
#define UAVRELAY_ALGORITHM(stem) ::uavrelay::planning::AlgorithmEntry uavrelay_algorithm_##stem()
