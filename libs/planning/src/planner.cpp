#include "uavrelay/planning/planner.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace uavrelay::planning {
namespace {

// Slack of the pruning test: a subtree is cut only when its bound is below the
// incumbent by more than rounding could explain (distance terms differ by >= 1e-12 per
// metre between distinct relay positions, far above this).
constexpr double kPruneSlack = 1e-13;

struct Search {
  const std::vector<mobility::RelayControl>& controls;
  const Objective& objective;
  int horizon;
  double step_s;
  double max_step_m;  ///< the furthest the relay can fly in one step
  bool prune;
  const StopRule* stop;  ///< null: search to the end
  bool stopped = false;
  PlanResult path;  ///< the sequence being explored (objective_value unused)
  PlanResult best;  ///< the incumbent; objective_value = -inf until the first leaf
  std::vector<std::size_t> path_index;  ///< control indices of `path`
  std::vector<std::size_t> best_index;  ///< control indices of `best`

  void take_path(double j) {
    best.objective_value = j;
    best.controls = path.controls;
    best.waypoints = path.waypoints;
    best.stage_values = path.stage_values;
    best_index = path_index;
  }

  // Greedy dive for a first incumbent: at every depth the child with the best stage
  // plus terminal bound (ties to the first). A good incumbent makes the bound prune
  // early; the exhaustive search below still decides, so the result is unchanged.
  void dive(mobility::RelayState state) {
    double value = 0.0;
    for (int depth = 0; depth < horizon; ++depth) {
      const auto k = static_cast<std::size_t>(depth);
      const int tau = depth + 1;
      const double left = static_cast<double>(horizon - tau);
      double best_score = -std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < controls.size(); ++c) {
        const mobility::RelayState next = mobility::step_relay(state, controls[c], step_s);
        const double stage = objective.stage(tau, next.position_m);
        ++best.nodes_expanded;
        const double score = stage + (tau == horizon ? objective.terminal(next.position_m)
                                                     : objective.terminal_bound(next.position_m, left * max_step_m));
        if (score > best_score) {
          best_score = score;
          path.controls[k] = controls[c];
          path.waypoints[k] = next;
          path.stage_values[k] = stage;
          path_index[k] = c;
        }
      }
      value += path.stage_values[k];
      state = path.waypoints[k];
    }
    take_path(value + objective.terminal(state.position_m));
  }

  void descend(const mobility::RelayState& state, int depth, double value) {
    const auto k = static_cast<std::size_t>(depth);
    double turn = std::numeric_limits<double>::quiet_NaN();
    mobility::RelayState next;
    Vec2 dir = Vec2::Zero();
    for (std::size_t c = 0; c < controls.size(); ++c) {
      if (stopped) return;
      const mobility::RelayControl& u = controls[c];
      path_index[k] = c;
      if (!(u.turn_rad == turn)) {  // controls are turn-major: one sin/cos per turn
        turn = u.turn_rad;
        next.heading_rad = mobility::wrap_angle(state.heading_rad + u.turn_rad);
        dir = Vec2(std::cos(next.heading_rad), std::sin(next.heading_rad));
      }
      // The arithmetic of mobility::step_relay (eq. 13-16), bit for bit.
      next.speed_mps = u.speed_mps;
      next.position_m = state.position_m + u.speed_mps * step_s * dir;
      const int tau = depth + 1;
      const double stage = objective.stage(tau, next.position_m);
      const double v = value + stage;
      if (++best.nodes_expanded % kStopCheckNodes == 0 && stop != nullptr && (*stop)(best.nodes_expanded)) {
        stopped = true;  // this node is still judged below; the search unwinds after it
      }
      path.controls[k] = u;
      path.waypoints[k] = next;
      path.stage_values[k] = stage;
      if (tau == horizon) {
        if (v < best.objective_value) continue;  // terminal <= 0: cannot reach the incumbent
        const double j = v + objective.terminal(next.position_m);
        // Better, or equal and earlier in control order: the optimum that comes first.
        if (j > best.objective_value || (j == best.objective_value && path_index < best_index)) {
          take_path(j);
        }
        continue;
      }
      // Upper bound: every remaining stage is at most 1; the terminal term is at most
      // its bound over the disk the relay can still reach.
      if (prune) {
        const double left = static_cast<double>(horizon - tau);
        const double bound = v + left + objective.terminal_bound(next.position_m, left * max_step_m);
        if (bound + kPruneSlack <= best.objective_value) continue;
      }
      descend(next, tau, v);
    }
  }
};

}  // namespace

PlanResult plan(const mobility::RelayState& start, Objective& objective,
                const HorizonPrediction& prediction, const PlannerSettings& settings) {
  if (settings.method == SearchMethod::kGreedySpeed) {
    return plan_greedy_speed(start, objective, prediction, settings);
  }
  settings.controls.validate();
  if (!(settings.step_s > 0.0)) throw std::invalid_argument("plan: step_s must be > 0");
  if (!(settings.range_m >= 0.0)) throw std::invalid_argument("plan: range_m must be >= 0");
  objective.prepare(prediction, settings.range_m);
  const auto controls = settings.controls.controls();
  const auto F = static_cast<std::size_t>(prediction.steps());
  const StopRule* stop = settings.stop ? &settings.stop : nullptr;
  Search s{controls, objective, prediction.steps(), settings.step_s, settings.controls.max_speed_mps() * settings.step_s,
           settings.branch_and_bound, stop, false, {}, {}, {}, {}};
  s.path.controls.resize(F);
  s.path.waypoints.resize(F);
  s.path.stage_values.resize(F);
  s.path_index.assign(F, 0);
  s.best.objective_value = -std::numeric_limits<double>::infinity();
  if (settings.branch_and_bound || stop != nullptr) s.dive(start);  // a stopped search still has a complete plan
  s.descend(start, 0, 0.0);
  s.best.status = s.stopped ? PlanStatus::kStoppedBestSoFar : PlanStatus::kExactSolution;
  s.best.predicted_connectivity = s.best.stage_values.front();
  return s.best;
}

PlanResult plan_greedy_speed(const mobility::RelayState& start, Objective& objective,
                             const HorizonPrediction& prediction, const PlannerSettings& settings) {
  settings.controls.validate();
  if (!(settings.step_s > 0.0)) throw std::invalid_argument("plan: step_s must be > 0");
  objective.prepare(prediction, settings.range_m);
  const int F = prediction.steps();
  const auto& turns = settings.controls.turns_rad;
  const auto& speeds = settings.controls.speeds_mps;
  PlanResult best;
  best.status = PlanStatus::kGreedySpeedHeuristic;
  best.objective_value = -std::numeric_limits<double>::infinity();
  PlanResult path;
  path.controls.resize(static_cast<std::size_t>(F));
  path.waypoints.resize(static_cast<std::size_t>(F));
  path.stage_values.resize(static_cast<std::size_t>(F));
  std::vector<std::size_t> digits(static_cast<std::size_t>(F), 0);  // heading sequence, base |turns|
  long sequences = 1;
  for (int k = 0; k < F; ++k) sequences *= static_cast<long>(turns.size());
  for (long seq = 0; seq < sequences; ++seq) {
    if (seq > 0 && settings.stop && settings.stop(best.nodes_expanded)) {
      best.status = PlanStatus::kStoppedBestSoFar;
      break;
    }
    long rest = seq;  // the first step's heading varies fastest (MATLAB's column-major order)
    for (int k = 0; k < F; ++k) {
      digits[static_cast<std::size_t>(k)] = static_cast<std::size_t>(rest % static_cast<long>(turns.size()));
      rest /= static_cast<long>(turns.size());
    }
    mobility::RelayState state = start;
    double j = 0.0;
    for (int k = 0; k < F; ++k) {
      const int tau = k + 1;
      double step_best = -std::numeric_limits<double>::infinity();
      for (double v : speeds) {  // greedy: the speed with the best own contribution
        const mobility::RelayControl u{v, turns[digits[static_cast<std::size_t>(k)]]};
        const mobility::RelayState next = mobility::step_relay(state, u, settings.step_s);
        const double stage = objective.stage(tau, next.position_m);
        const double own = stage + objective.greedy_step_term(tau, F, next.position_m);
        ++best.nodes_expanded;
        if (own > step_best) {
          step_best = own;
          path.controls[static_cast<std::size_t>(k)] = u;
          path.waypoints[static_cast<std::size_t>(k)] = next;
          path.stage_values[static_cast<std::size_t>(k)] = stage;
        }
      }
      j += step_best;
      state = path.waypoints[static_cast<std::size_t>(k)];
    }
    if (j > best.objective_value) {
      best.objective_value = j;
      best.controls = path.controls;
      best.waypoints = path.waypoints;
      best.stage_values = path.stage_values;
    }
  }
  best.predicted_connectivity = best.stage_values.front();
  return best;
}

PlanResult plan_hybrid(const mobility::RelayState& start, const HorizonPrediction& prediction,
                       const PlannerSettings& settings) {
  if (settings.method == SearchMethod::kGreedySpeed) {  // the authors' code: the switch per candidate
    StepwiseHybridObjective hybrid;
    PlanResult r = plan_greedy_speed(start, hybrid, prediction, settings);
    r.single_hop = !r.waypoints.empty() && hybrid.single_hop_at(1, r.waypoints.front().position_m);
    return r;
  }
  SingleHopObjective single(kDefaultEpsilonPerM, settings.single_hop_aggregation);
  PlanResult r = plan(start, single, prediction, settings);
  double sum = 0.0;  // summed product of rho_i along the single-hop optimum
  for (double v : r.stage_values) sum += v;
  r.single_hop = sum > 0.0;
  if (r.single_hop) return r;
  MultiHopObjective midpoint(MultiHopTerminal::kMidpoint);
  return plan(start, midpoint, prediction, settings);
}

}  // namespace uavrelay::planning
