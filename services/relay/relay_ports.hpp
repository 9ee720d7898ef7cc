#pragma once
// The relay's Fast DDS wiring: mission::RelayStepper's ports over the mission's
// readers and writers (telemetry, the radio's decisions, the other relays' plans;
// estimates, state, plan), the tick source, the control channel, an autopilot link
// (--source px4) and the airframe's record on disk.
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "../common/follower.hpp"
#include "px4_link.hpp"
#include "uavrelay/mission/airframe_file.hpp"
#include "uavrelay/mission/relay_stepper.hpp"
#include "uavrelay_msgs/msg/RadioDeliveryPubSubTypes.h"

namespace uavrelay::services {

/// The relay's options besides the mission's (uavrelay-relay --help).
struct RelayOptions {
  int relay_index = 1;
  Px4Options px4;
  double setpoint_hz = 10.0;
  std::vector<std::uint32_t> deaf_to_relay;  ///< testing: plans of these relays dropped as they arrive
  std::int64_t die_at_step = -1;             ///< testing: SIGKILL to itself as this step's tick arrives (a software death)
  std::string out_dir;          ///< overrides the mission's out
  double plan_budget_ms = -1.0;  ///< < 0: the default (mode's)
};

class DdsRelayPorts final : public mission::RelayPorts {
 public:
  DdsRelayPorts(transport::Participant& p, const Mission& m, const RelayOptions& o, const std::string& self,
                mission::AirframeFile& airframe)
      : m_(m), o_(o), self_(self), relay_count_(m.run.fleet.relays), airframe_(airframe),
        state_(p.writer<msg::RelayStatePubSubType>(m.topics.relay_state(self), transport::kRelayStateQos)),
        plan_(p.writer<msg::RelayPlanPubSubType>(m.topics.relay_plan(self), transport::kRelayOutputQos)),
        est_(p.writer<msg::TrackerEstimatePubSubType>(m.topics.relay_estimates(self), transport::kRelayOutputQos,
                                                      m.estimates_history())),
        follower_(p, m, self, Role::kRelay, restart_settings(m, airframe)) {
    if (o.px4.px4()) {
      autopilot_ = std::make_unique<Px4RelayLink>(p, o.px4.px4_namespace, *m.config.origin, m.config.scenario.sensors.altitude_m,
                                                  o.setpoint_hz, o.px4.max_age_s);
      spdlog::info("own state from PX4: {}; setpoints at {:g} Hz to {}", autopilot_->topic(), o.setpoint_hz,
                   transport::px4_topic(o.px4.px4_namespace, "in", "trajectory_setpoint"));
    }
    for (auto id : m.trajectory.ids) {
      auto [it, ok] = telemetry_.emplace(id, p.reader<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos));
      follower_.loop.attach(it->second);
    }
    // Several relays: the others' plans (rt/relay<j>/plan), index j - 1 for relay j.
    for (int j = 1; j <= relay_count_ && relay_count_ > 1; ++j) {
      if (j == o.relay_index) continue;
      auto [it, ok] = peer_plans_.emplace(static_cast<std::size_t>(j - 1),
                                          p.reader<msg::RelayPlanPubSubType>(m.topics.relay_plan(sim::relay_namespace(j, relay_count_)),
                                                                             transport::kRelayOutputQos));
      follower_.loop.attach(it->second);
    }
    if (m.run.radio.kind != radio::RadioKind::kIdeal) {  // a simulated radio decides which telemetry arrives, and when
      decisions_.emplace(p.reader<msg::RadioDeliveryPubSubType>(m.topics.radio(sim::relay_namespace(o.relay_index, relay_count_)),
                                                                transport::kRadioQos));
      follower_.loop.attach(*decisions_);
    }
    // Secure missions: the recorder must read these before the start, and the plan the
    // other relays too (recorder + K - 1).
    follower_.startup.need(state_, 1);
    follower_.startup.need(plan_, relay_count_);
    follower_.startup.need(est_, 1);
    for (auto& entry : telemetry_) follower_.startup.need(entry.second, 1);
    for (auto& entry : peer_plans_) follower_.startup.need(entry.second, 1);
    if (decisions_) follower_.startup.need(*decisions_, 1);
    follower_.watch_start();
    follower_.observers.watch(state_);
    follower_.observers.watch(est_);
    follower_.observers.watch(plan_);
    follower_.ticks.ready_when([this] {
      // The plans are VOLATILE: a relay that starts before its peers' plan writers matched
      // would miss their first plans.
      const bool peers_matched = std::all_of(peer_plans_.begin(), peer_plans_.end(), [](auto& e) { return e.second.matched() > 0; });
      // Lockstep: every tracker's telemetry writer matched. A tracker is ready once its
      // writer exists, but the relay may not have discovered it yet (64 trackers: seconds),
      // and at step 0 it would wait one lease and fly on without it.
      const bool trackers_matched = !m_.lockstep() || std::all_of(telemetry_.begin(), telemetry_.end(), [](auto& e) {
        return e.second.matched() > 0;
      });
      return est_.matched() > 0 && plan_.matched() > 0 && peers_matched && trackers_matched && (!autopilot_ || autopilot_->has_fix());
    });
  }

  Follower& follower() { return follower_; }
  Px4RelayLink* autopilot() { return autopilot_.get(); }

  double now_s() override { return wall_s(); }
  bool stop_requested() override { return services::stop_requested().load(); }
  mission::TickView ticks() override {
    follower_.ticks.drain();
    const auto& f = follower_.ticks.follower();
    return {f.newest_step(), f.current_step(), f.newest_t_s(), f.backlog()};
  }
  void take_telemetry(std::vector<mission::IncomingSample>& out) override {
    for (auto& [id, reader] : telemetry_) {
      std::vector<msg::TrackerTelemetry> got;
      reader.take(got);
      for (const auto& g : got) out.push_back({id, g.step(), to_sample(g)});
    }
  }
  void take_decisions(std::vector<mission::RadioDecisionIn>& out) override {
    if (!decisions_) return;
    std::vector<msg::RadioDelivery> got;
    decisions_->take(got);
    for (const auto& d : got) out.push_back({d.step(), d.uav_ids(), d.delivered(), d.hops(), d.delay_steps()});
  }
  void take_peer_plans(std::vector<mission::PlanIn>& out) override {
    for (auto& [j, reader] : peer_plans_) {
      std::vector<msg::RelayPlan> got;
      reader.take(got);
      if (std::find(o_.deaf_to_relay.begin(), o_.deaf_to_relay.end(), j + 1) != o_.deaf_to_relay.end()) got.clear();  // (testing)
      for (const auto& g : got) {
        mission::PlanIn in{j, g.step(), {}};
        for (std::size_t w = 0; w < g.waypoints_x_m().size() && w < g.waypoints_y_m().size(); ++w) {
          in.positions_m.emplace_back(g.waypoints_x_m()[w], g.waypoints_y_m()[w]);
        }
        out.push_back(std::move(in));
      }
    }
  }
  bool tracker_alive(std::uint32_t id) override {
    const auto& r = telemetry_.at(id);
    return r.alive_writers() > 0 || r.matched() > 0;
  }
  bool peer_alive(std::size_t j) override {
    const auto& r = peer_plans_.at(j);
    return r.alive_writers() > 0 || r.matched() > 0;
  }
  void wait(double max_s, std::size_t awaiting) override {
    follower_.wait(max_s, awaiting);
  }
  std::optional<mobility::RelayState> own_state(double step_began_s) override {
    return autopilot_->state_at(step_began_s, m_.config.time_scale);
  }
  void fly_to(const mobility::RelayState& next) override { autopilot_->fly_to(next); }
  void publish(const mission::RelayStepOut& out) override;
  void save_airframe(const mission::AirframeRecord& record) override { airframe_.save(record); }
  void say(Level level, const std::string& line) override { log_at(level, line); }

 private:
  // The tick source of a restart (in its run): it starts at the newest tick.
  static mission::FollowerSettings restart_settings(const Mission& m, const mission::AirframeFile& airframe) {
    auto fs = follower_settings(m);
    fs.restarting_in_run = airframe.record() ? airframe.record()->run.id : 0;
    return fs;
  }

  const Mission& m_;
  const RelayOptions& o_;
  std::string self_;
  int relay_count_;
  mission::AirframeFile& airframe_;
  transport::Writer<msg::RelayStatePubSubType> state_;
  transport::Writer<msg::RelayPlanPubSubType> plan_;
  transport::Writer<msg::TrackerEstimatePubSubType> est_;
  std::map<std::uint32_t, transport::Reader<msg::TrackerTelemetryPubSubType>> telemetry_;
  std::map<std::size_t, transport::Reader<msg::RelayPlanPubSubType>> peer_plans_;
  std::optional<transport::Reader<msg::RadioDeliveryPubSubType>> decisions_;
  Follower follower_;
  std::unique_ptr<Px4RelayLink> autopilot_;
};

// Estimates first, then the state that counts them, then the plan.
inline void DdsRelayPorts::publish(const mission::RelayStepOut& out) {
  const auto step = out.step;
  const double t_s = out.t_s;
  for (const auto& e : out.estimates) {
    msg::TrackerEstimate est;
    stamp_step(est, t_s, step);
    est.uav_id(e.uav_id);
    const auto& x = e.estimate;
    est.position_m({x.position_m().x(), x.position_m().y(), x.position_m().z()});
    est.velocity_mps({x.velocity_mps().x(), x.velocity_mps().y(), x.velocity_mps().z()});
    std::array<double, 36> cov{};
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) cov[static_cast<std::size_t>(6 * r + c)] = x.P(r, c);
    est.covariance(cov);
    est.stale(e.stale);
    est.samples_fused(e.samples_fused);
    est.samples_rejected(e.samples_rejected);
    est.heard(e.heard);
    est.sample_age_s(e.sample_age_s);
    if (!est_.write(est)) spdlog::error("estimate write refused by the middleware (step {})", step);
  }
  follower_.control.set_rejected(out.rejected_total);
  const sim::RelayStep& rstep = out.relay;
  msg::RelayState st;
  stamp_step(st, t_s, step);
  st.position_m({rstep.state.position_m.x(), rstep.state.position_m.y(), m_.config.scenario.sensors.altitude_m});
  st.heading_rad(rstep.state.heading_rad);
  st.speed_mps(rstep.state.speed_mps);
  st.estimate_count(static_cast<std::uint32_t>(out.estimates.size()));
  st.missed_uav_ids(out.missed_uav_ids);
  st.missed_plans(out.missed_plans);
  if (!state_.write(st)) spdlog::error("state write refused by the middleware (step {})", step);
  msg::RelayPlan plan;
  stamp_step(plan, t_s, step);
  plan.algorithm(std::string(sim::to_string(m_.config.algorithm)));
  plan.compute_ms(out.compute_ms);
  const auto waypoint = [&plan](const mobility::RelayState& w) {
    plan.waypoints_x_m().push_back(w.position_m.x());
    plan.waypoints_y_m().push_back(w.position_m.y());
    plan.waypoints_heading_rad().push_back(w.heading_rad);
    plan.waypoints_speed_mps().push_back(w.speed_mps);
  };
  if (rstep.plan) {
    plan.mode(rstep.single_hop_mode ? msg::RelayPlan_Constants::MODE_SINGLE_HOP : msg::RelayPlan_Constants::MODE_MULTI_HOP);
    plan.status(rstep.plan->status == planning::PlanStatus::kExactSolution ? msg::RelayPlan_Constants::STATUS_EXACT
                : rstep.plan->status == planning::PlanStatus::kStoppedBestSoFar
                    ? msg::RelayPlan_Constants::STATUS_DEADLINE_BEST_SO_FAR
                    : msg::RelayPlan_Constants::STATUS_GREEDY_HEURISTIC);
    plan.objective_value(rstep.plan->objective_value);
    plan.predicted_connectivity(rstep.plan->predicted_connectivity);
    for (const auto& w : rstep.plan->waypoints) waypoint(w);
  } else {
    plan.mode(msg::RelayPlan_Constants::MODE_BASELINE);
    plan.status(msg::RelayPlan_Constants::STATUS_NO_PLAN);
    waypoint(rstep.next);  // where it will be next: what the other relays plan with (sim::announce)
  }
  if (!plan_.write(plan)) spdlog::error("plan write refused by the middleware (step {})", step);
}

}  // namespace uavrelay::services
