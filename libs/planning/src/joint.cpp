#include "uavrelay/planning/joint.hpp"

#include <limits>
#include <stdexcept>

namespace uavrelay::planning {

JointPlan plan_joint_pair(const mobility::RelayState& a, const mobility::RelayState& b, RelayPlanner& planner,
                          const HorizonPrediction& prediction, const PlannerSettings& settings) {
  prediction.validate();
  const int F = prediction.steps();
  const std::vector<mobility::RelayControl> controls = settings.controls.controls();
  if (controls.empty()) throw std::invalid_argument("plan_joint_pair: no controls");
  PlannerSettings inner = settings;
  inner.stop = {};
  JointPlan best;
  best.a.objective_value = -std::numeric_limits<double>::infinity();
  // A's sequence as an odometer over control indices, first step slowest (control order).
  std::vector<std::size_t> index(static_cast<std::size_t>(F), 0);
  std::vector<mobility::RelayState> path(static_cast<std::size_t>(F));
  HorizonPrediction with_a;
  while (true) {
    mobility::RelayState s = a;
    std::vector<Vec2> positions;
    for (std::size_t t = 0; t < index.size(); ++t) {
      s = mobility::step_relay(s, controls[index[t]], settings.step_s);
      path[t] = s;
      positions.push_back(s.position_m);
    }
    with_a = prediction;
    add_certain_nodes(with_a, {positions});
    PlanResult rb = planner.plan(b, with_a, inner);
    ++best.sequences_a;
    if (rb.objective_value > best.a.objective_value) {
      best.b = rb;
      best.a.status = rb.status;
      best.a.objective_value = rb.objective_value;
      best.a.predicted_connectivity = rb.predicted_connectivity;
      best.a.stage_values = rb.stage_values;  // the joint stages
      best.a.waypoints = path;
      best.a.controls.clear();
      for (std::size_t c : index) best.a.controls.push_back(controls[c]);
    }
    best.a.nodes_expanded += rb.nodes_expanded;
    std::size_t t = index.size();
    while (t > 0 && ++index[t - 1] == controls.size()) index[--t] = 0;
    if (t == 0) break;
  }
  best.a.single_hop = false;
  return best;
}

}  // namespace uavrelay::planning
