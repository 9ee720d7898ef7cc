#include "uavrelay/mission/relay_stepper.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/run.hpp"

namespace uavrelay::mission {

namespace {

using Level = RelayPorts::Level;

GateSettings gate_settings(const RelayStepperSettings& s) {
  GateSettings gs;
  gs.roster = s.roster;
  gs.wait_s = s.timings.relay_waits_for_tracker_s;
  // Steps in flight: tick T goes out once everyone (the relay too) reported step
  // T - W, so a genuine sample is at most W steps ahead of the newest tick the relay
  // has seen, and W - 1 waiting ticks are normal (real time: 1).
  gs.future_step_tolerance = s.window;
  gs.future_stamp_tolerance_s = static_cast<double>(gs.future_step_tolerance) * s.step_s;
  gs.radio = s.radio;
  return gs;
}

}  // namespace

std::string describe_rejection(const estimation::TelemetrySample& s, estimation::SampleVerdict v,
                               const estimation::FilterBankSettings& limits) {
  const auto bad3 = [](const char* name, const estimation::Vec3& x, auto bad) {
    for (int i = 0; i < 3; ++i) {
      if (bad(x[i])) return fmt::format("{}[{}] = {}", name, i, x[i]);
    }
    return std::string();
  };
  using estimation::SampleVerdict;
  if (v == SampleVerdict::kRejectedNonFinite) {
    if (!std::isfinite(s.stamp_s)) return "t_s is not finite";
    const auto nf = [](double x) { return !std::isfinite(x); };
    for (auto [name, vec] : {std::pair{"position_m", s.position_m}, {"velocity_mps", s.velocity_mps}, {"accel_mps2", s.accel_mps2}}) {
      if (auto d = bad3(name, vec, nf); !d.empty()) return d + " is not finite";
    }
  }
  if (v == SampleVerdict::kRejectedImplausible) {
    if (s.velocity_mps.norm() > limits.max_speed_mps) return fmt::format("|velocity_mps| = {:.1f} > {}", s.velocity_mps.norm(), limits.max_speed_mps);
    if (s.accel_mps2.norm() > limits.max_accel_mps2) return fmt::format("|accel_mps2| = {:.1f} > {}", s.accel_mps2.norm(), limits.max_accel_mps2);
    return "position_m beyond the plausibility limit";
  }
  if (v == SampleVerdict::kRejectedInnovation) return "position_m/velocity_mps inconsistent with the filter's prediction";
  return std::string(estimation::to_string(v));
}

RelayStepper::RelayStepper(RelayPorts& ports, RelayStepperSettings settings, std::optional<AirframeRecord> record, MissionRun run)
    : ports_(ports),
      settings_(std::move(settings)),
      node_(settings_.relay, settings_.roster),
      gate_(gate_settings(settings_)),
      exchange_({settings_.relays, settings_.self, settings_.timings.relay_waits_for_tracker_s}),
      record_(std::move(record)),
      run_(std::move(run)) {
  if (settings_.self >= settings_.relays) throw std::invalid_argument("RelayStepper: self must be below relays");
  if (!settings_.telemetry_topic) settings_.telemetry_topic = [](std::uint32_t id) { return fmt::format("tracker{}", id); };
  if (!settings_.plan_topic) settings_.plan_topic = [](std::size_t k) { return fmt::format("relay{}/plan", k); };
}

void RelayStepper::drain_decisions() {
  if (!settings_.radio) return;
  std::vector<RadioDecisionIn> got;
  ports_.take_decisions(got);
  const auto& roster = settings_.roster;
  for (const auto& d : got) {
    // (a decision naming other trackers is a mission mismatch, refused loudly)
    if (d.uav_ids != roster || d.delivered.size() != roster.size() || d.hops.size() != roster.size() ||
        d.delay_steps.size() != roster.size()) {
      throw std::runtime_error(fmt::format("radio decision of step {} is not for this mission's trackers ({}): another "
                                           "mission's radio on this domain?", d.step, fmt::join(d.uav_ids, ", ")));
    }
    std::vector<radio::Delivery> per;
    for (std::size_t i = 0; i < roster.size(); ++i) {
      if (d.delay_steps[i] < 0) throw std::runtime_error(fmt::format("radio decision of step {}: negative delay", d.step));
      per.push_back({d.delivered[i], d.hops[i], d.delay_steps[i]});
    }
    (void)gate_.decide(d.step, per);  // a repeat (a restarted relay's history) changes nothing
  }
}

void RelayStepper::log_rejection(std::uint32_t topic_id, std::uint32_t uav_id, std::int64_t step, const std::string& why) {
  const long n = ++rejections_logged_[topic_id];
  if (log_nth(n)) {
    say(Level::kWarning, fmt::format("rejected sample #{} on {} (uav_id {}, step {}): {}", n, settings_.telemetry_topic(topic_id),
                                     uav_id, step, why));
  }
}

std::size_t RelayStepper::idle() {
  view_ = ports_.ticks();
  drain_decisions();
  ports_.take_telemetry(early_);
  // Before the first tick, samples wait here: the gate judges steps and stamps against
  // the clock, and a restarted relay gets the trackers' history first.
  if (view_.newest_step >= 0) {
    for (const auto& in : early_) {
      const auto v = gate_.offer(in, std::max(view_.newest_step, view_.current_step), view_.newest_t_s);
      if (v == GateVerdict::kQueued || v == GateVerdict::kNotDelivered) continue;
      // Samples claiming another UAV's id are counted under id 0 (not a tracker).
      node_.reject(v == GateVerdict::kWrongId ? 0 : in.topic_id, counted_as(v));
      log_rejection(in.topic_id, in.sample.id, in.step,
                    v == GateVerdict::kFutureStamp
                        ? fmt::format("t_s = {} later than the mission time {} + {} s", in.sample.stamp_s, view_.newest_t_s,
                                      gate_.settings().future_stamp_tolerance_s)
                        : to_string(v));
    }
    early_.clear();
  }
  for (const auto id : settings_.roster) gate_.set_alive(id, ports_.tracker_alive(id));
  if (settings_.relays > 1) {
    std::vector<PlanIn> plans;
    ports_.take_peer_plans(plans);
    for (const auto& in : plans) {
      if (!exchange_.offer(in) && log_nth(++plans_refused_)) {
        say(Level::kWarning, fmt::format("refused plan #{} on {} (step {}): a position not finite, no waypoints, or a step far ahead",
                                         plans_refused_, settings_.plan_topic(in.relay + 1), in.step));
      }
    }
    if (view_.newest_step >= 0) {
      for (std::size_t j = 0; j < settings_.relays; ++j) {
        if (j != settings_.self) exchange_.set_alive(j, ports_.peer_alive(j));
      }
    }
  }
  const auto wait_s = settings_.timings.relay_waits_for_tracker_s;
  for (const auto& e : exchange_.take_events()) {
    const std::string peer = sim::relay_namespace(static_cast<int>(e.relay) + 1, static_cast<int>(settings_.relays));
    if (e.kind == PeerEvent::Kind::kBack) {
      say(Level::kInfo, fmt::format("{} is back (its plan of step {}): planning with it again", peer, e.step));
    } else if (e.kind == PeerEvent::Kind::kLostLiveliness) {
      say(Level::kWarning, fmt::format("{} left (its plan writer is gone) at step {}: planning without it, its airframe loiters", peer, e.step));
    } else {
      say(Level::kWarning, fmt::format("{} silent for {:.3f} s at step {}: planning without it, its airframe loiters", peer, wait_s, e.step));
    }
  }
  for (const auto& e : gate_.take_events()) {
    if (e.kind == GateEvent::Kind::kBack) {
      say(Level::kInfo, fmt::format("tracker {} is back (step {}): fusing it again", e.id, e.step));
    } else if (e.kind == GateEvent::Kind::kLostLiveliness) {
      say(Level::kWarning, fmt::format("tracker {} left (liveliness lost) at step {}: predicting it from its filter", e.id, e.step));
    } else {
      say(Level::kWarning, fmt::format("tracker {} silent for {:.3f} s at step {}: predicting it from its filter", e.id, wait_s, e.step));
    }
  }
  return 0;  // between steps the relay waits for the tick only
}

void RelayStepper::begin_run(const Tick& tick) {
  run_.id = tick.run_id;
  if (!record_) return;
  if (const std::string d = run_differences(record_->run, run_); !d.empty()) {
    say(Level::kWarning, fmt::format("{} holds the airframe record of another mission run (step {}; {}): flying this mission from its start",
                                     settings_.airframe_name, record_->step, d));
    record_.reset();
    return;
  }
  const auto at = resume_from(*record_, tick.step);
  node_.resume(at.state);
  resumed_logs_ = 3;
  say(Level::kWarning, fmt::format("resuming at step {} from the airframe's record of step {} ({}): x {:.3f} m, y {:.3f} m, heading {:.4f} rad",
                                   tick.step, record_->step, to_string(at.kind), at.state.position_m.x(), at.state.position_m.y(),
                                   at.state.heading_rad));
}

template <class Ready, class Awaiting>
bool RelayStepper::gather(Ready ready, Awaiting awaiting) {
  for (;;) {
    idle();
    if (ready() || ports_.stop_requested()) break;
    ports_.wait(0.02, awaiting());  // sleep until the last awaited sample
  }
  idle();  // events of the last ready()
  return !ports_.stop_requested();
}

RelayStepper::StepEnd RelayStepper::step(const Tick& tick) {
  const double tick_wall_s = ports_.now_s();
  view_ = ports_.ticks();  // (after the tick was taken: what waits behind it)
  if (step_ < 0) begin_run(tick);
  step_ = tick.step;
  const auto& roster = settings_.roster;
  // Behind: more ticks wait than the window allows (the clock went on without this
  // relay, or real time outran it): catch up instead of waiting.
  gate_.begin_step(step_, ports_.now_s(), view_.backlog >= static_cast<std::size_t>(settings_.window));
  // The radio's decision is waited for longer than the clock waits for the radio
  // (mission/timings.hpp); past that the mission is over without it.
  const double decision_deadline_s = ports_.now_s() + settings_.timings.relay_waits_for_radio_s;
  bool radio_silent = false;
  const bool going = gather(
      [&] {
        if (gate_.ready(ports_.now_s())) return true;
        if (ports_.stop_requested()) return false;  // (gather stops)
        if (!gate_.decided(step_) && ports_.now_s() > decision_deadline_s) radio_silent = true;
        return radio_silent;
      },
      [&] { return gate_.awaiting(); });
  if (radio_silent) {
    say(Level::kError, fmt::format("step {}: no decision from the simulated radio (uavrelay-radio, {}) within {:g} s: aborting", step_,
                                   settings_.radio_topic, settings_.timings.relay_waits_for_radio_s));
    return StepEnd::kRadioSilent;
  }
  if (!going) return StepEnd::kSignalled;
  const auto heard = gate_.fuse([&](const IncomingSample& s) {
    const auto v = node_.ingest(s.sample);
    if (!estimation::accepted(v)) log_rejection(s.topic_id, s.sample.id, s.step, describe_rejection(s.sample, v, node_.bank().settings()));
    return v;
  });
  RelayStepOut out;
  out.step = step_;
  out.t_s = tick.t_s;
  for (std::size_t i = 0; i < roster.size(); ++i) {
    if (gate_.missed()[i]) out.missed_uav_ids.push_back(roster[i]);
  }
  if (const long n = telemetry_missed_.add(out.missed_uav_ids); log_nth(n)) {
    say(Level::kWarning, fmt::format("step {}: telemetry of tracker {} not here when the step was fused{} (#{})", step_,
                                     fmt::join(out.missed_uav_ids, ", "), settings_.lockstep ? ": the step is incomplete" : "", n));
  }
  if (settings_.autopilot) {  // where the airframe is, not where the plan said it would be
    if (const auto own = ports_.own_state(tick_wall_s)) {
      node_.resume(*own);
    } else if (log_nth(++own_state_missing_)) {
      say(Level::kWarning, fmt::format("step {}: no fix from the autopilot for {:g} s: planning from the relay's own prediction (#{})", step_,
                                       settings_.autopilot_max_age_s, own_state_missing_));
    }
  }
  // Several relays: the plans this step is planned on (sim::peers_for), waited for up
  // to one wait each (PlanExchange).
  std::vector<sim::PeerPlan> peers;
  if (settings_.relays > 1) {
    exchange_.begin_step(step_, ports_.now_s());
    if (!gather([&] { return exchange_.ready(ports_.now_s()); }, [&] { return exchange_.awaiting(); })) return StepEnd::kSignalled;
    std::vector<sim::AnnouncedPlan> board;
    for (const auto& b : exchange_.board()) board.push_back({b.alive, b.step, b.positions_m});
    peers = sim::peers_for(settings_.self, step_, board);
    for (const std::size_t j : exchange_.missed()) out.missed_plans.push_back(static_cast<std::uint32_t>(j + 1));
    if (const long n = plans_missed_.add(out.missed_plans); log_nth(n)) {
      say(Level::kWarning, fmt::format("step {}: planned without the plan of relay {} (late or silent){} (#{})", step_,
                                       fmt::join(out.missed_plans, ", "), settings_.lockstep ? ": the step is incomplete" : "", n));
    }
  }
  const double t0 = ports_.now_s();
  planning::StopRule stop;
  if (settings_.plan_budget_ms > 0.0) {
    stop = [this, deadline = t0 + settings_.plan_budget_ms / 1000.0](long) { return ports_.now_s() >= deadline; };
  }
  out.relay = node_.step(tick.t_s, stop, peers);
  out.compute_ms = 1000.0 * (ports_.now_s() - t0);
  const sim::RelayStep& rstep = out.relay;
  if (settings_.autopilot) ports_.fly_to(rstep.next);
  if (rstep.plan && rstep.plan->status == planning::PlanStatus::kStoppedBestSoFar && log_nth(++deadline_steps_)) {
    say(Level::kWarning, fmt::format("step {}: planning deadline ({:g} ms) reached after {} nodes: flying the best plan found so far (#{})",
                                     step_, settings_.plan_budget_ms, rstep.plan->nodes_expanded, deadline_steps_));
  }
  for (std::size_t j = 0; j < rstep.ids.size(); ++j) {
    const auto id = rstep.ids[j];
    const auto ri = static_cast<std::size_t>(std::find(roster.begin(), roster.end(), id) - roster.begin());
    const auto counters = node_.bank().counters(id);
    out.estimates.push_back({id, rstep.estimates[j], gate_.lost(id), static_cast<std::uint32_t>(counters.accepted_count()),
                             static_cast<std::uint32_t>(counters.rejected()), ri < heard.size() && heard[ri],
                             sim::sample_age_s(node_.bank(), id, tick.t_s)});
  }
  out.rejected_total = static_cast<std::uint32_t>(node_.bank().counters().rejected());
  ports_.publish(out);
  ports_.save_airframe({run_, step_, rstep.state, rstep.next});
  if (resumed_logs_ > 0) {  // after a restart, say where the first steps were flown from
    --resumed_logs_;
    say(Level::kInfo, fmt::format("step {}: at x {:.3f} m, y {:.3f} m", step_, rstep.state.position_m.x(), rstep.state.position_m.y()));
  }
  return StepEnd::kDone;
}

int RelayStepper::fold_misses(int status) {
  // What the steps were made without (lockstep: incomplete steps, status 3; real time: events).
  const auto report = [&](const MissTally& tally, const char* what, const char* noun, const char* real_time) {
    if (tally.steps() == 0) return;
    say(Level::kWarning, fmt::format("{} at {} steps: {}{}", what, tally.steps(), tally.describe(noun),
                                     settings_.lockstep ? " (lockstep: those steps are incomplete)" : real_time));
    if (settings_.lockstep && status == code(ExitStatus::kComplete)) status = code(ExitStatus::kIncomplete);
  };
  report(telemetry_missed_, "telemetry missed", "tracker", " (real time: events, fused late or predicted)");
  report(plans_missed_, "planned without another relay's plan", "relay", " (real time: events)");
  return status;
}

void RelayStepper::write_verdicts(std::ostream& out) const {
  out << "uav_id,verdict,count\n";
  std::vector<std::uint32_t> ids(settings_.roster.begin(), settings_.roster.end());
  ids.push_back(0);  // samples on a topic that did not match their uav_id
  for (auto id : ids) {
    const auto c = node_.bank().counters(id);
    for (std::size_t v = 0; v < estimation::kSampleVerdictCount; ++v) {
      const auto verdict = static_cast<estimation::SampleVerdict>(v);
      if (c.count(verdict) > 0) out << id << "," << estimation::to_string(verdict) << "," << c.count(verdict) << "\n";
    }
  }
}

void RelayStepper::say_totals() {
  if (deadline_steps_ > 0) {
    say(Level::kWarning, fmt::format("{} steps flew the best plan found by the planning deadline ({:g} ms)", deadline_steps_,
                                     settings_.plan_budget_ms));
  }
  if (settings_.autopilot && own_state_missing_ > 0) {
    say(Level::kWarning, fmt::format("{} steps planned without a fresh fix from the autopilot", own_state_missing_));
  }
}

std::string RelayStepper::summary(int status) const {
  return fmt::format("{} at step {}; samples fused {}, rejected {}{}{}", describe_exit(status), step_,
                     node_.bank().counters().accepted_count(), node_.bank().counters().rejected(),
                     settings_.radio ? fmt::format(", not delivered by the radio {}", gate_.undelivered()) : "",
                     plans_refused_ > 0 ? fmt::format(", other relays' plans refused {}", plans_refused_) : "");
}

}  // namespace uavrelay::mission
