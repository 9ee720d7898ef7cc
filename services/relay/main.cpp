// uavrelay-relay: the relay UAV. On every clock tick it gathers the trackers'
// telemetry through the mission's telemetry gate (libs/mission), fuses it (rejecting
// and counting bad samples), plans with the library planner, publishes its estimates,
// state and plan, and reports the step done. In simulation it flies its own plan and
// keeps the airframe's record so a restarted relay resumes where the airframe is. On
// an airframe (--source px4) it reads its state from its PX4 autopilot and streams the
// plan to it as setpoints (px4_link.hpp). In real time a planning deadline cuts a
// search that would outlast the step: the relay flies the best plan found by then and
// says so (the plan's status, the log).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../common/service.hpp"
#include "px4_link.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mission/airframe.hpp"
#include "uavrelay/mission/airframe_file.hpp"
#include "uavrelay/mission/gate.hpp"
#include "uavrelay/mission/miss_tally.hpp"
#include "uavrelay/mission/plan_exchange.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/nodes.hpp"
#include "uavrelay/sim/run.hpp"
#include "uavrelay_msgs/msg/RadioDeliveryPubSubTypes.h"

using namespace uavrelay;
using namespace uavrelay::services;
namespace fs = std::filesystem;

namespace {

// Which field made a sample non-finite or implausible (for the log).
std::string describe(const estimation::TelemetrySample& s, estimation::SampleVerdict v,
                     const estimation::FilterBankSettings& limits) {
  const auto bad3 = [](const char* name, const estimation::Vec3& x, const std::function<bool(double)>& bad) {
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The relay UAV of a mission: filter bank + planner; rt/[<ns>/]relay/{state,plan,estimates}.", "uavrelay-relay"};
  MissionOptions mission;
  std::string out_dir;
  Px4Options px4_options;
  double setpoint_hz = 10.0;
  double plan_budget_ms = -1.0;
  int relay_index = 1;
  std::vector<std::uint32_t> deaf_to, deaf_to_relay;
  add_mission_options(app, mission, argv[0]);
  app.add_option("--deaf-to", deaf_to, "testing: drop this tracker's telemetry as it arrives (a relay that cannot hear it)")->group("");
  app.add_option("--deaf-to-relay", deaf_to_relay, "testing: drop this relay's plans as they arrive (a relay that cannot hear it)")
      ->group("");
  app.add_option("--relay-index", relay_index,
                 "which of the mission's relay.count relays this is (1..K): namespace relay<k> and priority k when K > 1")
      ->check(CLI::Range(1, config::limits::kMaxRelays))
      ->capture_default_str();
  app.add_option("--out", out_dir, "where relay_samples.csv and the airframe record go (default: the mission's out)")
      ->check(cli::kNonEmpty);
  add_px4_options(app, px4_options,
                  "where the relay's own state comes from: sim (it flies its plan exactly) or px4 (its autopilot's "
                  "vehicle_local_position, and the plan goes to the autopilot as setpoints; needs real time and mission.origin)");
  px4_options.px4_only.push_back(
      app.add_option("--setpoint-hz", setpoint_hz, "rate of the setpoint stream to PX4 (PX4 needs at least 2 Hz)")
          ->check(cli::in_range(2.0, 1000.0, "Hz"))
          ->capture_default_str());
  app.add_option("--plan-budget-ms", plan_budget_ms,
                 "planning deadline per step in wall milliseconds; past it the relay flies the best plan found so far "
                 "(default: half the step's wall period in real time, none in lockstep; 0: none)")
      ->check(CLI::Range(0.0, 60000.0));
  return cli::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission, argv[0]);
    if (!out_dir.empty()) m.config.out_dir = out_dir;
    const int relay_count = m.run.fleet.relays;
    if (relay_index > relay_count) {
      throw cli::UsageError(fmt::format("--relay-index {}: the mission flies {} relay{} (relay.count)", relay_index, relay_count,
                                        relay_count == 1 ? "" : "s"));
    }
    // One relay keeps the names "relay", relay/state, relay_samples.csv; relay k of K > 1
    // is "relay<k>" everywhere (topics, participant, step reports, files).
    const std::string self = sim::relay_namespace(relay_index, relay_count);
    setup_logging(self);
    install_signal_handlers();
    const auto& sc = m.config.scenario;
    const sim::RelaySettings& rs = m.run.relay;
    const auto& roster = m.trajectory.ids;
    sim::RelayNode node(rs, roster);
    require_px4_source_for_px4_options(px4_options);
    if (px4_options.px4()) require_px4_mission(m);
    // Lockstep waits for every step, so no deadline (the trace stays exact); real time
    // gives the search half the step by default.
    const double budget_ms = plan_budget_ms >= 0.0 ? plan_budget_ms : (m.lockstep() ? 0.0 : 500.0 * m.period_s());

    // The simulated airframe's record (libs/mission/airframe.hpp).
    const fs::path airframe = fs::path(m.config.out_dir) / (self + "_airframe.state");
    fs::create_directories(m.config.out_dir);
    mission::AirframeFile airframe_file(airframe.string());
    std::optional<mission::AirframeRecord> record = airframe_file.record();
    if (airframe_file.unreadable()) {  // (empty: a relay that died before its first step; nothing to resume)
      spdlog::warn("ignoring {}: not an airframe record of this version (one that names its mission run)", airframe.string());
    }
    mission::MissionRun run{0, m.config.scenario_id, m.config.seed};  // its id: the first tick's

    auto p = join_mission(m, self);
    std::unique_ptr<Px4RelayLink> autopilot;
    if (px4_options.px4()) {
      const auto& ns = px4_options.px4_namespace;
      autopilot = std::make_unique<Px4RelayLink>(*p, ns, *m.config.origin, sc.sensors.altitude_m, setpoint_hz, px4_options.max_age_s);
      spdlog::info("own state from PX4: {}; setpoints at {:g} Hz to {}", autopilot->topic(), setpoint_hz,
                   transport::px4_topic(ns, "in", "trajectory_setpoint"));
    }
    std::map<std::uint32_t, transport::Reader<msg::TrackerTelemetryPubSubType>> telemetry;
    transport::WaitLoop loop;
    for (auto id : roster) {
      auto [it, ok] = telemetry.emplace(id, p->reader<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos));
      loop.attach(it->second);
    }
    auto state_writer = p->writer<msg::RelayStatePubSubType>(m.topics.relay_state(self), transport::kRelayStateQos);
    auto plan_writer = p->writer<msg::RelayPlanPubSubType>(m.topics.relay_plan(self), transport::kRelayOutputQos);
    auto est_writer = p->writer<msg::TrackerEstimatePubSubType>(m.topics.relay_estimates(self), transport::kRelayOutputQos, m.estimates_history());
    // Several relays: the others' plans (rt/relay<j>/plan), exchanged by sim/fleet.hpp's
    // rules (libs/mission/plan_exchange.hpp). Index j - 1 for relay j; none for K = 1.
    std::map<std::size_t, transport::Reader<msg::RelayPlanPubSubType>> peer_plans;
    for (int j = 1; j <= relay_count && relay_count > 1; ++j) {
      if (j == relay_index) continue;
      auto [it, ok] = peer_plans.emplace(static_cast<std::size_t>(j - 1),
                                         p->reader<msg::RelayPlanPubSubType>(m.topics.relay_plan(sim::relay_namespace(j, relay_count)),
                                                                             transport::kRelayOutputQos));
      loop.attach(it->second);
    }
    StepReporter reporter(*p, m, self);
    auto fs_settings = follower_settings(m);
    fs_settings.restarting_in_run = record ? record->run.id : 0;  // a restart (in its run) starts at the newest tick
    TickSource ticks(*p, m, reporter, loop, fs_settings);
    ControlChannel control(*p, m, self);
    ticks.report_to(control);
    // Secure missions: the recorder must read these before the start, and the plan the
    // other relays too (recorder + K - 1).
    StartupMatches startup(m, Role::kRelay);
    startup.need(state_writer, 1);
    startup.need(plan_writer, relay_count);
    startup.need(est_writer, 1);
    for (auto& entry : telemetry) startup.need(entry.second, 1);
    for (auto& entry : peer_plans) startup.need(entry.second, 1);
    // A simulated radio (uavrelay-radio) decides which telemetry arrives, and when.
    const bool radio_on = m.run.radio.kind != radio::RadioKind::kIdeal;
    std::optional<transport::Reader<msg::RadioDeliveryPubSubType>> decisions;
    if (radio_on) {
      decisions.emplace(p->reader<msg::RadioDeliveryPubSubType>(m.topics.radio(), transport::kRadioQos));
      loop.attach(*decisions);
      startup.need(*decisions, 1);
    }
    ticks.watch(startup);
    ticks.ready_when([&] {
      // The plans are VOLATILE: a relay that starts before its peers' plan writers matched
      // would miss their first plans.
      const bool peers_matched = std::all_of(peer_plans.begin(), peer_plans.end(), [](auto& e) { return e.second.matched() > 0; });
      // Lockstep: every tracker's telemetry writer matched. A tracker is ready once its
      // writer exists, but the relay may not have discovered it yet (64 trackers: seconds),
      // and at step 0 it would wait one lease and fly on without it.
      const bool trackers_matched = !m.lockstep() || std::all_of(telemetry.begin(), telemetry.end(), [](auto& e) {
        return e.second.matched() > 0;
      });
      return est_writer.matched() > 0 && plan_writer.matched() > 0 && peers_matched && trackers_matched &&
             (!autopilot || autopilot->has_fix());
    });

    mission::GateSettings gs;
    gs.roster = roster;
    const mission::ProtocolTimings timings = m.timings();
    gs.wait_s = timings.relay_waits_for_tracker_s;
    // Steps in flight: tick T goes out once everyone (the relay too) reported step
    // T - W, so a genuine sample is at most W steps ahead of the newest tick the relay
    // has seen, and W - 1 waiting ticks are normal (real time: 1).
    const int window = m.lockstep() ? m.config.lockstep_window : 1;
    gs.future_step_tolerance = window;
    gs.future_stamp_tolerance_s = static_cast<double>(gs.future_step_tolerance) * m.trajectory.step_s;
    gs.radio = radio_on;
    mission::TelemetryGate gate(gs);
    mission::PlanExchange exchange({static_cast<std::size_t>(relay_count), static_cast<std::size_t>(relay_index - 1), gs.wait_s});
    long plans_refused = 0;
    // The radio's decisions, into the gate (roster order; a decision naming other
    // trackers is a mission mismatch, refused loudly).
    const auto drain_decisions = [&] {
      if (!decisions) return;
      std::vector<msg::RadioDelivery> got;
      decisions->take(got);
      for (const auto& d : got) {
        if (d.uav_ids() != roster || d.delivered().size() != roster.size() || d.hops().size() != roster.size() ||
            d.delay_steps().size() != roster.size()) {
          throw std::runtime_error(fmt::format("radio decision of step {} is not for this mission's trackers ({}): another "
                                               "mission's radio on this domain?", d.step(), fmt::join(d.uav_ids(), ", ")));
        }
        std::vector<radio::Delivery> per;
        for (std::size_t i = 0; i < roster.size(); ++i) {
          if (d.delay_steps()[i] < 0) throw std::runtime_error(fmt::format("radio decision of step {}: negative delay", d.step()));
          per.push_back({d.delivered()[i], d.hops()[i], d.delay_steps()[i]});
        }
        (void)gate.decide(d.step(), per);  // a repeat (a restarted relay's history) changes nothing
      }
    };
    std::map<std::uint32_t, long> rejections_logged;
    const auto log_rejection = [&](std::uint32_t topic_id, std::uint32_t uav_id, std::int64_t step, const std::string& why) {
      const long n = ++rejections_logged[topic_id];
      if (mission::log_nth(n)) {
        spdlog::warn("rejected sample #{} on {} (uav_id {}, step {}): {}", n, m.topics.telemetry(topic_id), uav_id, step, why);
      }
    };
    // Takes every waiting sample into the gate (so no reader condition stays
    // triggered). Before the first tick, samples wait here: the gate judges steps and
    // stamps against the clock, and a restarted relay gets the trackers' history first.
    std::vector<mission::IncomingSample> early;
    const auto drain_telemetry = [&]() -> std::size_t {
      ticks.drain();
      drain_decisions();
      const auto& f = ticks.follower();
      for (auto& [id, reader] : telemetry) {
        std::vector<msg::TrackerTelemetry> got;
        reader.take(got);
        if (std::find(deaf_to.begin(), deaf_to.end(), id) != deaf_to.end()) continue;  // (--deaf-to: testing)
        for (const auto& g : got) early.push_back({id, g.step(), to_sample(g)});
      }
      if (f.newest_step() >= 0) {
        for (const auto& in : early) {
          const auto v = gate.offer(in, std::max(f.newest_step(), f.current_step()), f.newest_t_s());
          if (v == mission::GateVerdict::kQueued || v == mission::GateVerdict::kNotDelivered) continue;
          // Samples claiming another UAV's id are counted under id 0 (not a tracker).
          node.reject(v == mission::GateVerdict::kWrongId ? 0 : in.topic_id, mission::counted_as(v));
          log_rejection(in.topic_id, in.sample.id, in.step,
                        v == mission::GateVerdict::kFutureStamp
                            ? fmt::format("t_s = {} later than the mission time {} + {} s", in.sample.stamp_s, f.newest_t_s(),
                                          gs.future_stamp_tolerance_s)
                            : mission::to_string(v));
        }
        early.clear();
      }
      for (auto& [id, reader] : telemetry) {
        gate.set_alive(id, reader.alive_writers() > 0 || reader.matched() > 0);
      }
      for (auto& [j, reader] : peer_plans) {
        std::vector<msg::RelayPlan> got;
        reader.take(got);
        if (std::find(deaf_to_relay.begin(), deaf_to_relay.end(), j + 1) != deaf_to_relay.end()) got.clear();  // (testing)
        for (const auto& g : got) {
          mission::PlanIn in{j, g.step(), {}};
          for (std::size_t w = 0; w < g.waypoints_x_m().size() && w < g.waypoints_y_m().size(); ++w) {
            in.positions_m.emplace_back(g.waypoints_x_m()[w], g.waypoints_y_m()[w]);
          }
          if (!exchange.offer(in) && mission::log_nth(++plans_refused)) {
            spdlog::warn("refused plan #{} on {} (step {}): a position not finite, no waypoints, or a step far ahead", plans_refused,
                         m.topics.relay_plan(sim::relay_namespace(static_cast<int>(j) + 1, relay_count)), g.step());
          }
        }
        if (f.newest_step() >= 0) exchange.set_alive(j, reader.alive_writers() > 0 || reader.matched() > 0);
      }
      for (const auto& e : exchange.take_events()) {
        const std::string peer = sim::relay_namespace(static_cast<int>(e.relay) + 1, relay_count);
        if (e.kind == mission::PeerEvent::Kind::kBack) {
          spdlog::info("{} is back (its plan of step {}): planning with it again", peer, e.step);
        } else if (e.kind == mission::PeerEvent::Kind::kLostLiveliness) {
          spdlog::warn("{} left (its plan writer is gone) at step {}: planning without it, its airframe loiters", peer, e.step);
        } else {
          spdlog::warn("{} silent for {:.3f} s at step {}: planning without it, its airframe loiters", peer, gs.wait_s, e.step);
        }
      }
      for (const auto& e : gate.take_events()) {
        if (e.kind == mission::GateEvent::Kind::kBack) {
          spdlog::info("tracker {} is back (step {}): fusing it again", e.id, e.step);
        } else if (e.kind == mission::GateEvent::Kind::kLostLiveliness) {
          spdlog::warn("tracker {} left (liveliness lost) at step {}: predicting it from its filter", e.id, e.step);
        } else {
          spdlog::warn("tracker {} silent for {:.3f} s at step {}: predicting it from its filter", e.id, gs.wait_s, e.step);
        }
      }
      return 0;  // between steps the relay waits for the tick only
    };
    spdlog::info("domain {}, {} F={} R={:g} km, {} trackers; waiting for the clock", m.config.domain_id,
                 sim::to_string(m.config.algorithm), m.config.horizon, m.config.range_m / 1000.0, roster.size());
    if (budget_ms > 0.0) spdlog::info("planning deadline {:g} ms per step", budget_ms);
    long deadline_steps = 0, own_state_missing = 0;
    // Telemetry due at a step that had not arrived when the relay fused it, per tracker
    // (TelemetryGate::missed): in lockstep each makes its step incomplete (the recorder
    // marks the row, this relay exits 3); in real time an event.
    // The same for another relay's plan this one planned a step without.
    mission::MissTally telemetry_missed, plans_missed;

    std::int64_t step = -1;
    int resumed_logs = 0;
    int status = cli::kExitOk;
    while (const auto next_tick = ticks.next(drain_telemetry)) {
      const mission::Tick tick = *next_tick;
      const double tick_wall_s = wall_s();
      if (step < 0) run.id = tick.run_id;
      if (step < 0 && record) {
        if (const std::string d = mission::run_differences(record->run, run); !d.empty()) {
          spdlog::warn("{} holds the airframe record of another mission run (step {}; {}): flying this mission from its start",
                       airframe.string(), record->step, d);
          record.reset();
        }
      }
      if (step < 0 && record) {
        const auto at = mission::resume_from(*record, tick.step);
        node.resume(at.state);
        resumed_logs = 3;
        spdlog::warn("resuming at step {} from the airframe's record of step {} ({}): x {:.3f} m, y {:.3f} m, heading {:.4f} rad",
                     tick.step, record->step, mission::to_string(at.kind), at.state.position_m.x(), at.state.position_m.y(),
                     at.state.heading_rad);
      }
      step = tick.step;
      // Behind: more ticks wait than the window allows (the clock went on without this
      // relay, or real time outran it): catch up instead of waiting.
      gate.begin_step(step, wall_s(), ticks.follower().backlog() >= static_cast<std::size_t>(window));
      // The radio's decision is waited for longer than the clock waits for the radio
      // (mission/timings.hpp); past that the mission is over without it.
      const double decision_deadline_s = wall_s() + timings.relay_waits_for_radio_s;
      bool radio_silent = false;
      for (;;) {  // gather this step's telemetry from every tracker not known lost
        drain_telemetry();
        if (gate.ready(wall_s()) || stop_requested().load()) break;
        if (!gate.decided(step) && wall_s() > decision_deadline_s) {
          radio_silent = true;
          break;
        }
        loop.wait(std::chrono::milliseconds(20), gate.awaiting());  // sleep until the last awaited sample
      }
      if (radio_silent) {
        spdlog::error("step {}: no decision from the simulated radio (uavrelay-radio, {}) within {:g} s: aborting", step,
                      m.topics.radio(), timings.relay_waits_for_radio_s);
        status = cli::kExitAborted;
        break;
      }
      drain_telemetry();  // events of the last ready()
      if (stop_requested().load()) {
        status = signal_exit();
        break;
      }
      const auto heard = gate.fuse([&](const mission::IncomingSample& s) {
        const auto v = node.ingest(s.sample);
        if (!estimation::accepted(v)) log_rejection(s.topic_id, s.sample.id, s.step, describe(s.sample, v, node.bank().settings()));
        return v;
      });
      std::vector<std::uint32_t> missed_ids;
      for (std::size_t i = 0; i < roster.size(); ++i) {
        if (gate.missed()[i]) missed_ids.push_back(roster[i]);
      }
      if (const long n = telemetry_missed.add(missed_ids); mission::log_nth(n)) {
        spdlog::warn("step {}: telemetry of tracker {} not here when the step was fused{} (#{})", step, fmt::join(missed_ids, ", "),
                     m.lockstep() ? ": the step is incomplete" : "", n);
      }
      if (autopilot) {  // where the airframe is, not where the plan said it would be
        if (const auto own = autopilot->state_at(tick_wall_s, m.config.time_scale)) {
          node.resume(*own);
        } else if (mission::log_nth(++own_state_missing)) {
          spdlog::warn("step {}: no fix from the autopilot for {:g} s: planning from the relay's own prediction (#{})", step,
                       px4_options.max_age_s, own_state_missing);
        }
      }
      // Several relays: the plans this step is planned on (sim::peers_for), waited for up
      // to one wait each (PlanExchange).
      std::vector<sim::PeerPlan> peers;
      std::vector<std::uint32_t> missed_plans;  // relays (1..K) this step was planned without, alive
      if (relay_count > 1) {
        exchange.begin_step(step, wall_s());
        for (;;) {
          drain_telemetry();
          if (exchange.ready(wall_s()) || stop_requested().load()) break;
          loop.wait(std::chrono::milliseconds(20), exchange.awaiting());
        }
        drain_telemetry();  // events of the last ready()
        if (stop_requested().load()) {
          status = signal_exit();
          break;
        }
        std::vector<sim::AnnouncedPlan> board;
        for (const auto& b : exchange.board()) board.push_back({b.alive, b.step, b.positions_m});
        peers = sim::peers_for(static_cast<std::size_t>(relay_index - 1), step, board);
        for (const std::size_t j : exchange.missed()) missed_plans.push_back(static_cast<std::uint32_t>(j + 1));
        if (const long n = plans_missed.add(missed_plans); mission::log_nth(n)) {
          spdlog::warn("step {}: planned without the plan of relay {} (late or silent){} (#{})", step, fmt::join(missed_plans, ", "),
                       m.lockstep() ? ": the step is incomplete" : "", n);
        }
      }
      const double t0 = wall_s();
      planning::StopRule stop;
      if (budget_ms > 0.0) stop = [deadline = t0 + budget_ms / 1000.0](long) { return wall_s() >= deadline; };
      const sim::RelayStep rstep = node.step(tick.t_s, stop, peers);
      const double compute_ms = 1000.0 * (wall_s() - t0);
      if (autopilot) autopilot->fly_to(rstep.next);
      if (rstep.plan && rstep.plan->status == planning::PlanStatus::kStoppedBestSoFar &&
          mission::log_nth(++deadline_steps)) {
        spdlog::warn("step {}: planning deadline ({:g} ms) reached after {} nodes: flying the best plan found so far (#{})", step,
                     budget_ms, rstep.plan->nodes_expanded, deadline_steps);
      }
      // Estimates first, then the state that counts them, then the plan.
      std::uint32_t count = 0;
      for (std::size_t j = 0; j < rstep.ids.size(); ++j) {
        const auto id = rstep.ids[j];
        const auto ri = static_cast<std::size_t>(std::find(roster.begin(), roster.end(), id) - roster.begin());
        const estimation::Estimate* e = &rstep.estimates[j];
        msg::TrackerEstimate est;
        transport::to_stamp(tick.t_s, est.stamp());
        est.t_s(tick.t_s);
        est.step(step);
        est.uav_id(id);
        est.position_m({e->position_m().x(), e->position_m().y(), e->position_m().z()});
        est.velocity_mps({e->velocity_mps().x(), e->velocity_mps().y(), e->velocity_mps().z()});
        std::array<double, 36> cov{};
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c) cov[static_cast<std::size_t>(6 * r + c)] = e->P(r, c);
        est.covariance(cov);
        est.stale(gate.lost(id));
        const auto counters = node.bank().counters(id);
        est.samples_fused(static_cast<std::uint32_t>(counters.accepted_count()));
        est.samples_rejected(static_cast<std::uint32_t>(counters.rejected()));
        est.heard(ri < heard.size() && heard[ri]);
        est.sample_age_s(sim::sample_age_s(node.bank(), id, tick.t_s));
        if (!est_writer.write(est)) spdlog::error("estimate write refused by the middleware (step {})", step);
        ++count;
      }
      control.set_rejected(static_cast<std::uint32_t>(node.bank().counters().rejected()));
      msg::RelayState st;
      transport::to_stamp(tick.t_s, st.stamp());
      st.t_s(tick.t_s);
      st.step(step);
      st.position_m({rstep.state.position_m.x(), rstep.state.position_m.y(), sc.sensors.altitude_m});
      st.heading_rad(rstep.state.heading_rad);
      st.speed_mps(rstep.state.speed_mps);
      st.estimate_count(count);
      st.missed_uav_ids(missed_ids);
      st.missed_plans(missed_plans);
      if (!state_writer.write(st)) spdlog::error("state write refused by the middleware (step {})", step);
      msg::RelayPlan plan;
      transport::to_stamp(tick.t_s, plan.stamp());
      plan.t_s(tick.t_s);
      plan.step(step);
      plan.algorithm(std::string(sim::to_string(m.config.algorithm)));
      plan.compute_ms(compute_ms);
      if (rstep.plan) {
        plan.mode(rstep.single_hop_mode ? msg::RelayPlan_Constants::MODE_SINGLE_HOP : msg::RelayPlan_Constants::MODE_MULTI_HOP);
        plan.status(rstep.plan->status == planning::PlanStatus::kExactSolution ? msg::RelayPlan_Constants::STATUS_EXACT
                    : rstep.plan->status == planning::PlanStatus::kStoppedBestSoFar
                        ? msg::RelayPlan_Constants::STATUS_DEADLINE_BEST_SO_FAR
                        : msg::RelayPlan_Constants::STATUS_GREEDY_HEURISTIC);
        plan.objective_value(rstep.plan->objective_value);
        plan.predicted_connectivity(rstep.plan->predicted_connectivity);
        for (const auto& w : rstep.plan->waypoints) {
          plan.waypoints_x_m().push_back(w.position_m.x());
          plan.waypoints_y_m().push_back(w.position_m.y());
          plan.waypoints_heading_rad().push_back(w.heading_rad);
          plan.waypoints_speed_mps().push_back(w.speed_mps);
        }
      } else {
        plan.mode(msg::RelayPlan_Constants::MODE_BASELINE);
        plan.status(msg::RelayPlan_Constants::STATUS_NO_PLAN);
        // Where it will be next: what the other relays plan with (sim::announce).
        plan.waypoints_x_m().push_back(rstep.next.position_m.x());
        plan.waypoints_y_m().push_back(rstep.next.position_m.y());
        plan.waypoints_heading_rad().push_back(rstep.next.heading_rad);
        plan.waypoints_speed_mps().push_back(rstep.next.speed_mps);
      }
      if (!plan_writer.write(plan)) spdlog::error("plan write refused by the middleware (step {})", step);
      airframe_file.save({run, step, rstep.state, rstep.next});
      if (resumed_logs > 0) {  // after a restart, say where the first steps were flown from
        --resumed_logs;
        spdlog::info("step {}: at x {:.3f} m, y {:.3f} m", step, rstep.state.position_m.x(), rstep.state.position_m.y());
      }
      reporter.done(step);
    }
    if (status == cli::kExitOk) status = ticks.end_status(true);
    // What the steps were made without (lockstep: incomplete steps, status 3; real time: events).
    const auto report_misses = [&](const mission::MissTally& tally, const char* what, const char* noun, const char* real_time) {
      if (tally.steps() == 0) return;
      spdlog::warn("{} at {} steps: {}{}", what, tally.steps(), tally.describe(noun),
                   m.lockstep() ? " (lockstep: those steps are incomplete)" : real_time);
      if (m.lockstep() && status == cli::kExitOk) status = cli::kExitIncomplete;
    };
    report_misses(telemetry_missed, "telemetry missed", "tracker", " (real time: events, fused late or predicted)");
    report_misses(plans_missed, "planned without another relay's plan", "relay", " (real time: events)");
    if (const auto why = airframe_file.close()) {  // (written with pwrite(2): close is where a deferred error shows)
      spdlog::error("cannot close {}: {}: the airframe record may be lost", airframe.string(), *why);
      status = cli::kExitFailure;
    }
    if ((status == cli::kExitOk || status == cli::kExitIncomplete) && step >= 0) fs::remove(airframe);  // mission complete: the next one starts fresh
    // Sample verdicts, per tracker: in the log and next to the recorder's outputs.
    std::ofstream f(fs::path(m.config.out_dir) / (self + "_samples.csv"));
    f << "uav_id,verdict,count\n";
    std::vector<std::uint32_t> ids(roster.begin(), roster.end());
    ids.push_back(0);  // samples on a topic that did not match their uav_id
    for (auto id : ids) {
      const auto c = node.bank().counters(id);
      for (std::size_t v = 0; v < estimation::kSampleVerdictCount; ++v) {
        const auto verdict = static_cast<estimation::SampleVerdict>(v);
        if (c.count(verdict) > 0) f << id << "," << estimation::to_string(verdict) << "," << c.count(verdict) << "\n";
      }
    }
    f.close();
    if (!f) {
      spdlog::error("cannot write {}", (fs::path(m.config.out_dir) / (self + "_samples.csv")).string());
      status = cli::kExitFailure;
    }
    if (deadline_steps > 0) spdlog::warn("{} steps flew the best plan found by the planning deadline ({:g} ms)", deadline_steps, budget_ms);
    if (autopilot) {
      if (own_state_missing > 0) spdlog::warn("{} steps planned without a fresh fix from the autopilot", own_state_missing);
      autopilot->log_summary();
      autopilot.reset();  // stops the setpoint stream
    }
    spdlog::info("{} at step {}; samples fused {}, rejected {}{}{}",
                 mission::describe_exit(status), step,
                 node.bank().counters().accepted_count(), node.bank().counters().rejected(),
                 radio_on ? fmt::format(", not delivered by the radio {}", gate.undelivered()) : "",
                 plans_refused > 0 ? fmt::format(", other relays' plans refused {}", plans_refused) : "");
    control.close();  // commands still waiting said, the last health sample out (flushed below)
    if (!p->flush(std::chrono::milliseconds(2000))) spdlog::warn("not every reader acknowledged the last samples");
    if (status == cli::kExitOk || status == cli::kExitIncomplete) leave_by_lease(status);  // (files closed above)
    return status;
  });
}
