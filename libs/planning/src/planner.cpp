#include "uavrelay/planning/planner.hpp"

#include <limits>
#include <stdexcept>

namespace uavrelay::planning {
namespace {

struct Search {
  const std::vector<mobility::RelayControl>& controls;
  const Objective& objective;
  int horizon;
  double step_s;
  bool prune;
  std::vector<mobility::RelayControl> path_u;
  std::vector<mobility::RelayState> path_x;
  double best = -std::numeric_limits<double>::infinity();
  PlanResult result;

  void descend(const mobility::RelayState& state, int depth, double value) {
    for (const mobility::RelayControl& u : controls) {
      const mobility::RelayState next = mobility::step_relay(state, u, step_s);
      const int tau = depth + 1;
      const double v = value + objective.stage(tau, next.position_m);
      ++result.nodes_expanded;
      path_u[static_cast<std::size_t>(depth)] = u;
      path_x[static_cast<std::size_t>(depth)] = next;
      if (tau == horizon) {
        const double j = v + objective.terminal(next.position_m);
        if (j > best) {  // strictly better: ties keep the earlier sequence
          best = j;
          result.objective_value = j;
          result.controls = path_u;
          result.waypoints = path_x;
        }
        continue;
      }
      // Upper bound: every remaining stage is at most 1, the terminal term at most 0.
      if (prune && v + static_cast<double>(horizon - tau) <= best) continue;
      descend(next, tau, v);
    }
  }
};

}  // namespace

PlanResult plan(const mobility::RelayState& start, Objective& objective,
                const HorizonPrediction& prediction, const PlannerSettings& settings) {
  settings.controls.validate();
  if (!(settings.step_s > 0.0)) throw std::invalid_argument("plan: step_s must be > 0");
  if (!(settings.range_m >= 0.0)) throw std::invalid_argument("plan: range_m must be >= 0");
  objective.prepare(prediction, settings.range_m);
  const auto controls = settings.controls.controls();
  Search s{controls, objective, prediction.steps(), settings.step_s, settings.branch_and_bound,
           std::vector<mobility::RelayControl>(static_cast<std::size_t>(prediction.steps())),
           std::vector<mobility::RelayState>(static_cast<std::size_t>(prediction.steps())), 
           -std::numeric_limits<double>::infinity(), PlanResult{}};
  s.descend(start, 0, 0.0);
  s.result.status = PlanStatus::kExactSolution;
  s.result.predicted_connectivity = objective.stage(1, s.result.waypoints.front().position_m);
  return s.result;
}

PlanResult plan_hybrid(const mobility::RelayState& start, const HorizonPrediction& prediction,
                       const PlannerSettings& settings, bool& used_single_hop) {
  SingleHopObjective single;
  PlanResult r = plan(start, single, prediction, settings);
  double sum = 0.0;
  for (int tau = 1; tau <= prediction.steps(); ++tau) {
    sum += single.stage(tau, r.waypoints[static_cast<std::size_t>(tau - 1)].position_m);
  }
  used_single_hop = sum > 0.0;
  if (used_single_hop) return r;
  MultiHopObjective midpoint(MultiHopTerminal::kMidpoint);
  return plan(start, midpoint, prediction, settings);
}

}  // namespace uavrelay::planning
