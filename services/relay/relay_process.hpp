#pragma once
// The relay process: its options, mission::RelayStepper's settings from the mission, and
// the process around the stepper (the airframe record, its Fast DDS ports, the loop, the
// sample verdicts and the summary).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "relay_ports.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/config/limits.hpp"

namespace uavrelay::services {

inline void add_relay_options(CLI::App& app, RelayOptions& o) {
  app.add_option("--deaf-to-relay", o.deaf_to_relay, "testing: drop this relay's plans as they arrive (a relay that cannot hear it)")
      ->group("");
  app.add_option("--die-at-step", o.die_at_step,
                 "testing: the process kills itself (SIGKILL) as this step's tick arrives, before it fuses or plans anything "
                 "of it (over DDS, the death sim::FleetSettings::dies_at_step injects in process)")
      ->group("");
  app.add_option("--relay-index", o.relay_index,
                 "which of the mission's relay.count relays this is (1..K): namespace relay<k> and priority k when K > 1")
      ->check(CLI::Range(1, config::limits::kMaxRelays))
      ->capture_default_str();
  app.add_option("--out", o.out_dir, "where relay_samples.csv and the airframe record go (default: the mission's out)")
      ->check(cli::kNonEmpty);
  add_px4_options(app, o.px4,
                  "where the relay's own state comes from: sim (it flies its plan exactly) or px4 (its autopilot's "
                  "vehicle_local_position, and the plan goes to the autopilot as setpoints; needs real time and mission.origin)");
  o.px4.px4_only.push_back(
      app.add_option("--setpoint-hz", o.setpoint_hz, "rate of the setpoint stream to PX4 (PX4 needs at least 2 Hz)")
          ->check(cli::in_range(2.0, 1000.0, "Hz"))
          ->capture_default_str());
  app.add_option("--plan-budget-ms", o.plan_budget_ms,
                 "planning deadline per step in wall milliseconds; past it the relay flies the best plan found so far "
                 "(default: half the step's wall period in real time, none in lockstep; 0: none)")
      ->check(CLI::Range(0.0, 60000.0));
}

/// The options over the mission (a usage error, status 2, for a relay the mission lacks).
inline void apply_relay_options(Mission& m, const RelayOptions& o) {
  if (!o.out_dir.empty()) m.config.out_dir = o.out_dir;
  if (o.relay_index > m.run.fleet.relays) {
    throw cli::UsageError(fmt::format("--relay-index {}: the mission flies {} relay{} (relay.count)", o.relay_index, m.run.fleet.relays,
                                      m.run.fleet.relays == 1 ? "" : "s"));
  }
  require_px4_source_for_px4_options(o.px4);
  if (o.px4.px4()) require_px4_mission(m);
}

/// The stepper's settings for relay `o.relay_index` of mission `m`.
inline mission::RelayStepperSettings relay_settings(const Mission& m, const RelayOptions& o, const std::string& airframe) {
  const int relay_count = m.run.fleet.relays;
  mission::RelayStepperSettings s;
  s.relay = m.run.relay;
  s.roster = m.trajectory.ids;
  s.timings = m.timings();
  s.lockstep = m.lockstep();
  s.window = m.lockstep() ? m.config.lockstep_window : 1;
  s.step_s = m.trajectory.step_s;
  s.radio = m.run.radio.kind != radio::RadioKind::kIdeal;
  s.relays = static_cast<std::size_t>(relay_count);
  s.self = static_cast<std::size_t>(o.relay_index - 1);
  // Lockstep waits for every step, so no deadline (the trace stays exact); real time
  // gives the search half the step by default.
  s.plan_budget_ms = o.plan_budget_ms >= 0.0 ? o.plan_budget_ms : (m.lockstep() ? 0.0 : 500.0 * m.period_s());
  s.autopilot = o.px4.px4();
  s.autopilot_max_age_s = o.px4.max_age_s;
  s.airframe_name = airframe;
  s.telemetry_topic = [&m](std::uint32_t id) { return m.topics.telemetry(id); };
  s.plan_topic = [&m, relay_count](std::size_t k) { return m.topics.relay_plan(sim::relay_namespace(static_cast<int>(k), relay_count)); };
  s.radio_topic = m.topics.radio(sim::relay_namespace(o.relay_index, relay_count));
  return s;
}

/// One relay process. One relay keeps the names "relay", relay/state, relay_samples.csv;
/// relay k of K > 1 is "relay<k>" everywhere (topics, participant, step reports, files).
class DdsRelay {
 public:
  DdsRelay(const Mission& m, const RelayOptions& o, const std::string& self)
      : m_(m), self_(self), die_at_step_(o.die_at_step), airframe_(std::filesystem::path(m.config.out_dir) / (self + "_airframe.state")),  // the simulated airframe's record
        airframe_file_((std::filesystem::create_directories(m.config.out_dir), airframe_.string())),
        p_(join_mission(m, self)), ports_(*p_, m, o, self, airframe_file_), settings_(relay_settings(m, o, airframe_.string())),
        stepper_(ports_, settings_, airframe_file_.record(), {0, m.config.scenario_id, m.config.seed}) {
    if (airframe_file_.unreadable()) {  // (empty: a relay that died before its first step; nothing to resume)
      spdlog::warn("ignoring {}: not an airframe record of this version (one that names its mission run)", airframe_.string());
    }
  }

  /// The mission: a step per tick; then the files and the summary; the status.
  int run() {
    using End = mission::RelayStepper::StepEnd;
    Follower& follower = ports_.follower();
    if (settings_.plan_budget_ms > 0.0) spdlog::info("planning deadline {:g} ms per step", settings_.plan_budget_ms);
    int status = follower.follow(true, true, [this] { return stepper_.idle(); }, [this](const mission::Tick& tick) -> std::optional<int> {
      if (tick.step == die_at_step_) ::raise(SIGKILL);  // (testing: a death that flushes nothing)
      switch (stepper_.step(tick)) {
        case End::kDone: return std::nullopt;
        case End::kRadioSilent: return cli::kExitAborted;
        case End::kSignalled: return signal_exit();
      }
      return cli::kExitFailure;
    });
    status = stepper_.fold_misses(status);
    if (auto* autopilot = ports_.autopilot()) autopilot->stop();  // the setpoint stream ends with the mission
    if (const auto why = airframe_file_.close()) {  // (written with pwrite(2): close is where a deferred error shows)
      spdlog::error("cannot close {}: {}: the airframe record may be lost", airframe_.string(), *why);
      status = cli::kExitFailure;
    }
    if ((status == cli::kExitOk || status == cli::kExitIncomplete) && stepper_.last_step() >= 0) {
      std::filesystem::remove(airframe_);  // complete: the next one starts fresh
    }
    const std::filesystem::path verdicts = std::filesystem::path(m_.config.out_dir) / (self_ + "_samples.csv");  // per tracker
    std::ofstream f(verdicts);
    stepper_.write_verdicts(f);
    f.close();
    if (!f) {
      spdlog::error("cannot write {}", verdicts.string());
      status = cli::kExitFailure;
    }
    stepper_.say_totals();
    if (auto* autopilot = ports_.autopilot()) autopilot->log_summary();
    spdlog::info("{}", stepper_.summary(status));
    return follower.finish(status);  // (files closed above)
  }

 private:
  const Mission& m_;
  std::string self_;
  std::int64_t die_at_step_;
  std::filesystem::path airframe_;
  mission::AirframeFile airframe_file_;
  std::unique_ptr<transport::Participant> p_;
  DdsRelayPorts ports_;
  mission::RelayStepperSettings settings_;
  mission::RelayStepper stepper_;
};

}  // namespace uavrelay::services
