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
  PlanResult path;  ///< the sequence being explored (objective_value unused)
  PlanResult best;  ///< the incumbent; objective_value = -inf until the first leaf

  void descend(const mobility::RelayState& state, int depth, double value) {
    const auto k = static_cast<std::size_t>(depth);
    for (const mobility::RelayControl& u : controls) {
      const mobility::RelayState next = mobility::step_relay(state, u, step_s);
      const int tau = depth + 1;
      const double stage = objective.stage(tau, next.position_m);
      const double v = value + stage;
      ++best.nodes_expanded;
      path.controls[k] = u;
      path.waypoints[k] = next;
      path.stage_values[k] = stage;
      if (tau == horizon) {
        const double j = v + objective.terminal(next.position_m);
        if (j > best.objective_value) {  // strictly better: ties keep the earlier sequence
          best.objective_value = j;
          best.controls = path.controls;
          best.waypoints = path.waypoints;
          best.stage_values = path.stage_values;
        }
        continue;
      }
      // Upper bound: every remaining stage is at most 1, the terminal term at most 0.
      if (prune && v + static_cast<double>(horizon - tau) <= best.objective_value) continue;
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
  const auto F = static_cast<std::size_t>(prediction.steps());
  Search s{controls, objective, prediction.steps(), settings.step_s, settings.branch_and_bound, {}, {}};
  s.path.controls.resize(F);
  s.path.waypoints.resize(F);
  s.path.stage_values.resize(F);
  s.best.objective_value = -std::numeric_limits<double>::infinity();
  s.descend(start, 0, 0.0);
  s.best.status = PlanStatus::kExactSolution;
  s.best.predicted_connectivity = s.best.stage_values.front();
  return s.best;
}

PlanResult plan_hybrid(const mobility::RelayState& start, const HorizonPrediction& prediction,
                       const PlannerSettings& settings, bool& used_single_hop) {
  SingleHopObjective single;
  PlanResult r = plan(start, single, prediction, settings);
  double sum = 0.0;  // summed product of rho_i along the single-hop optimum
  for (double v : r.stage_values) sum += v;
  used_single_hop = sum > 0.0;
  if (used_single_hop) return r;
  MultiHopObjective midpoint(MultiHopTerminal::kMidpoint);
  return plan(start, midpoint, prediction, settings);
}

}  // namespace uavrelay::planning
