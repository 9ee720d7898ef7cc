#include "uavrelay/sim/nodes.hpp"

#include <set>
#include <stdexcept>

#include "uavrelay/planning/joint.hpp"

namespace uavrelay::sim {

TrackerNode::TrackerNode(mobility::UavId id, SensorSettings sensors, std::uint64_t run_seed)
    : id_(id), sensors_(sensors), rng_(derive_seed(run_seed, id)) {}

estimation::TelemetrySample TrackerNode::sense(const mobility::TrackerState& truth, double t_s) {
  return sim::sense(truth, id_, t_s, sensors_, rng_);
}

std::unique_ptr<planning::RelayPlanner> make_planner(const Algorithm& algorithm,
                                                     const planning::PlannerSettings& settings) {
  const planning::AlgorithmEntry& e = algorithm.entry();
  return e.make ? e.make(settings) : nullptr;
}

std::vector<Vec2> RelayStep::positions_m() const {
  std::vector<Vec2> out;
  out.reserve(estimates.size());
  for (const auto& e : estimates) out.emplace_back(e.position_m().head<2>());
  return out;
}

RelayNode::RelayNode(RelaySettings settings, std::vector<mobility::UavId> roster)
    : settings_(std::move(settings)),
      bank_([&] {
        estimation::FilterBankSettings f = settings_.filter;
        f.roster = std::set<mobility::UavId>(roster.begin(), roster.end());
        return f;
      }()),
      planner_settings_([&] {
        planning::PlannerSettings ps;
        ps.range_m = settings_.range_m;
        ps.step_s = settings_.step_s;
        ps.controls = settings_.controls;
        return ps;
      }()),
      planner_(make_planner(settings_.algorithm, planner_settings_)) {
  if (settings_.horizon_steps < 1) throw std::invalid_argument("RelayNode: horizon_steps must be >= 1");
  if (!(settings_.step_s > 0.0)) throw std::invalid_argument("RelayNode: step_s must be > 0");
  settings_.controls.validate();
}

estimation::SampleVerdict RelayNode::ingest(const estimation::TelemetrySample& sample) {
  return bank_.ingest(sample);
}

bool RelayNode::observe(double t_s, RelayStep& out) {
  for (mobility::UavId id : bank_.ids()) {
    const auto last = bank_.last_stamp_s(id);
    if (!last || *last > t_s) continue;  // only what was measured by now
    if (auto e = bank_.estimate_at(id, t_s)) {
      out.ids.push_back(id);
      out.estimates.push_back(*e);
    }
  }
  const bool have = !out.estimates.empty();
  const std::vector<Vec2> positions = out.positions_m();
  if (!state_) {
    if (!have) {  // nothing known yet: wait at the origin
      out.state = mobility::RelayState{Vec2::Zero(), settings_.start_heading_rad, 0.0};
      out.next = out.state;
      return false;
    }
    state_ = mobility::RelayState{planning::center_of_mass(positions), settings_.start_heading_rad, 0.0};
  }
  const planning::AlgorithmInfo& algorithm = settings_.algorithm.info();
  if (algorithm.centroid && have) {
    state_->position_m = planning::center_of_mass(positions);  // the paper's baseline
  }
  out.state = *state_;
  if (!have) {  // lost every tracker: hold course at the slowest speed
    out.next = mobility::step_relay(*state_, {settings_.controls.speeds_mps.front(), 0.0}, settings_.step_s);
  } else if (algorithm.centroid) {
    out.next = *state_;
  }
  if (!have || algorithm.centroid) {
    state_ = out.next;
    return false;
  }
  return true;
}

planning::HorizonPrediction RelayNode::predict(double t_s, const RelayStep& out, const std::vector<PeerPlan>& peers) const {
  const planning::AlgorithmInfo& algorithm = settings_.algorithm.info();
  const int F = settings_.horizon_steps;
  planning::HorizonPrediction pred;
  pred.centers_m.resize(static_cast<std::size_t>(F));
  pred.radii_m.resize(static_cast<std::size_t>(F));
  if (algorithm.covariance) pred.position_sigma_m.resize(static_cast<std::size_t>(F));
  // Constant-velocity prediction of the states one step at a time; the paper's
  // radius is k |v| (eq. 2 with zero acceleration). Planners that ask also get the
  // filter's covariance propagated the same way (eq. 9 with the model's Q).
  const estimation::StepPropagation one(settings_.filter.model, settings_.step_s);
  for (std::size_t j = 0; j < out.estimates.size(); ++j) {
    const estimation::Estimate& e = out.estimates[j];
    estimation::State x = e.x;
    estimation::Cov p = e.P;
    for (int tau = 1; tau <= F; ++tau) {
      const auto t = static_cast<std::size_t>(tau - 1);
      one.mean(x);
      pred.centers_m[t].emplace_back(x.head<2>());
      pred.radii_m[t].push_back(settings_.uncertainty_k_s * x.segment<2>(3).norm());
      if (algorithm.covariance) {
        one.covariance(p);
        pred.position_sigma_m[t].push_back(planning::largest_sigma_m(p.topLeftCorner<2, 2>()));
      }
    }
    if (algorithm.covariance) pred.sample_age_s.push_back(t_s - *bank_.last_stamp_s(out.ids[j]));
  }
  if (algorithm.lookahead) {
    const double ahead_s = std::max(settings_.bridge_lookahead_s, F * settings_.step_s);
    for (const auto& e : out.estimates) {
      pred.lookahead_centers_m.emplace_back((e.position_m() + ahead_s * e.velocity_mps()).head<2>());
    }
  }
  if (!peers.empty()) {
    std::vector<std::vector<Vec2>> nodes;
    for (const PeerPlan& peer : peers) nodes.push_back(peer.positions_m);
    planning::add_certain_nodes(pred, nodes);
  }
  return pred;
}

void RelayNode::fly(RelayStep& out, const planning::HorizonPrediction& pred, const planning::StopRule& stop) {
  planning::PlannerSettings ps = planner_settings_;
  ps.stop = stop;
  out.plan = planner_->plan(*state_, pred, ps);
  out.single_hop_mode = out.plan->single_hop;
  out.next = out.plan->waypoints.front();
  state_ = out.next;
}

RelayStep RelayNode::step(double t_s, const planning::StopRule& stop, const std::vector<PeerPlan>& peers) {
  RelayStep out;
  if (observe(t_s, out)) fly(out, predict(t_s, out, peers), stop);
  return out;
}

RelayStep RelayNode::step_joint(double t_s, RelayNode& partner, RelayStep& partner_out) {
  RelayStep out;
  partner_out = RelayStep{};
  const bool mine = observe(t_s, out);
  const bool theirs = partner.observe(t_s, partner_out);
  if (!mine || !theirs) {  // one of them cannot plan: each plans alone on the other's hold
    if (mine) fly(out, predict(t_s, out, {PeerPlan{{partner_out.next.position_m}}}), {});
    if (theirs) partner.fly(partner_out, partner.predict(t_s, partner_out, {PeerPlan{{out.next.position_m}}}), {});
    return out;
  }
  const planning::HorizonPrediction pred = predict(t_s, out, {});
  planning::JointPlan joint = planning::plan_joint_pair(*state_, *partner.state_, *planner_, pred, planner_settings_);
  out.plan = std::move(joint.a);
  partner_out.plan = std::move(joint.b);
  out.next = out.plan->waypoints.front();
  partner_out.next = partner_out.plan->waypoints.front();
  state_ = out.next;
  partner.state_ = partner_out.next;
  return out;
}

}  // namespace uavrelay::sim
