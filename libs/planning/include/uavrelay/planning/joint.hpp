#pragma once
// Several relays (issue 14): the centralised reference for two relays. Each relay
// normally plans for itself on the others' announced plans (sim/fleet.hpp); this
// search plans both at once, to measure what that decentralisation costs.
#include "uavrelay/planning/algorithms.hpp"

namespace uavrelay::planning {

/// The two relays' plans, as if one planner flew both.
struct JointPlan {
  PlanResult a;  ///< relay A's sequence; objective_value = the joint J (as b's)
  PlanResult b;  ///< relay B's exact plan given A's sequence
  long sequences_a = 0;  ///< relay A sequences searched (|U|^F)
};

/// Every control sequence of relay A (|U|^F, depth first in control order) and, for
/// each, relay B's plan by `planner` on `prediction` with A's positions added as
/// certain nodes (add_certain_nodes): with an exact planner the joint optimum of
///   J = sum_tau stage(tau; A's p_tau, B's p_tau) + terminal(B's p_F)
/// over all |U|^2F pairs (81^F with the paper's 9 controls), found with |U|^F plans
/// of B. Ties go to the first A sequence. The stage is eq. 28 over the N + 2 nodes;
/// the Mayer term is B's own (A's terminal is not counted), so compare the pair's
/// connectivity (stage sums), not J, with the decentralised plans. Cost grows as
/// |U|^F plans: a reference for F <= 3, not a relay's per-step planner.
/// `settings.stop` is not consulted (a reference runs to the end).
[[nodiscard]] JointPlan plan_joint_pair(const mobility::RelayState& a, const mobility::RelayState& b,
                                        RelayPlanner& planner, const HorizonPrediction& prediction,
                                        const PlannerSettings& settings);

}  // namespace uavrelay::planning
