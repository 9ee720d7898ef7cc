#pragma once
// Receding-horizon discrete optimal control (eq. 19): choose the control sequence
// u_1..u_F from the relay's control set that maximises
//   J = sum_{tau=1..F} stage(tau, p_tau) + terminal(p_F),
// where p_tau follows the relay kinematics (eq. 13-16). The caller flies the first
// control and plans again next step.
#include <functional>
#include <vector>

#include "uavrelay/mobility/relay.hpp"
#include "uavrelay/planning/objectives.hpp"

namespace uavrelay::planning {

enum class PlanStatus {
  kExactSolution,         ///< the optimum over all |U|^F sequences
  kGreedySpeedHeuristic,  ///< best heading sequence with greedy speeds (authors' code); no optimality claim
  kStoppedBestSoFar,      ///< the stop rule ended the search: the best sequence found by then; no optimality claim
};

/// Ends a search early (a planning deadline, or a node budget): asked with the nodes
/// expanded so far, every kStopCheckNodes expansions (the greedy search: before each
/// heading sequence after the first); true stops the search, which returns the best
/// complete sequence found by then with status kStoppedBestSoFar. The caller owns any
/// clock: the planner never reads one. A search the rule never stops returns what it
/// would without a rule (nodes_expanded may grow by the first incumbent's dive).
using StopRule = std::function<bool(long nodes_expanded)>;
inline constexpr long kStopCheckNodes = 256;

struct PlanResult {
  PlanStatus status = PlanStatus::kExactSolution;
  double objective_value = 0.0;            ///< J of the chosen sequence
  double predicted_connectivity = 0.0;     ///< stage(1) of the chosen first move
  std::vector<double> stage_values;        ///< stage(tau) along the chosen sequence
  std::vector<mobility::RelayControl> controls;   ///< u_1..u_F
  std::vector<mobility::RelayState> waypoints;    ///< p_1..p_F
  long nodes_expanded = 0;                 ///< search tree nodes evaluated
  /// The plan maximised the single-hop stage (eq. 23): single-hop, and hybrid when it
  /// flew its single-hop plan; set by the algorithm's planner, not by plan().
  bool single_hop = false;
};

enum class SearchMethod {
  kExact,        ///< the text's model: all |U|^F sequences, exact (branch and bound)
  kGreedySpeed,  ///< the authors' code: plan_greedy_speed
};

struct PlannerSettings {
  double range_m = 100000.0;
  double step_s = 2.0;
  mobility::ControlSet controls;
  bool branch_and_bound = true;  ///< prune with sum(stage) <= steps left; same result
  SearchMethod method = SearchMethod::kExact;
  /// How hybrid's single-hop stage aggregates links (kMin in the `paper` preset).
  SingleHopAggregation single_hop_aggregation = SingleHopAggregation::kProduct;
  /// Empty: search to the end. Otherwise see StopRule: the exact search always has a
  /// complete incumbent first (the greedy dive), the greedy search its first sequence.
  StopRule stop;
};

/// With settings.method == kGreedySpeed this is plan_greedy_speed. Otherwise:
/// exact search of the |U|^F prefix tree, depth first in control order; a sequence
/// replaces the incumbent only when strictly better, so ties go to the first in
/// lexicographic control order (deterministic). Branch and bound prunes a subtree
/// when its value so far plus the steps left (stage <= 1, terminal <= 0) cannot beat
/// the incumbent, which never changes the result. With settings.stop the search may
/// end early (status kStoppedBestSoFar, the incumbent at that moment).
[[nodiscard]] PlanResult plan(const mobility::RelayState& start, Objective& objective,
                              const HorizonPrediction& prediction, const PlannerSettings& settings);

/// The authors' search (paper-notes §9, the `paper` preset): every |turns|^F heading
/// sequence, enumerated with the first step's heading varying fastest (MATLAB's
/// column-major order), the speed chosen greedily per step (the speed with the best
/// stage value plus Objective::greedy_step_term: the terminal term at the last step,
/// and the authors' single-hop's distance term at every step; ties to the first
/// speed), the best sequence by the sum of those (ties to the first in enumeration
/// order). Both orders were found against the authors' own counts (docs/results.md,
/// "The `paper` preset against the authors' code"). A heuristic: status kGreedySpeedHeuristic.
[[nodiscard]] PlanResult plan_greedy_speed(const mobility::RelayState& start, Objective& objective,
                                           const HorizonPrediction& prediction,
                                           const PlannerSettings& settings);

/// Hybrid (paper Sec. V-B, paper-notes §8): the single-hop plan when its optimum has a
/// positive summed product of rho_i, else the midpoint plan; PlanResult::single_hop tells which.
/// With settings.method == kGreedySpeed (the `paper` preset) it is the authors' code
/// instead: plan_greedy_speed over StepwiseHybridObjective, which switches per candidate;
/// single_hop then tells how the first step was valued.
/// A stop rule applies to both searches (a stopped single-hop search decides on its best
/// so far; the midpoint search then asks the rule again from its own first incumbent).
[[nodiscard]] PlanResult plan_hybrid(const mobility::RelayState& start,
                                     const HorizonPrediction& prediction,
                                     const PlannerSettings& settings);

}  // namespace uavrelay::planning
