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

#include <filesystem>
#include <fstream>

#include "relay_ports.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/config/limits.hpp"

using namespace uavrelay;
using namespace uavrelay::services;
namespace fs = std::filesystem;

namespace {

// One mission run of this relay: the stepper (libs/mission) over its Fast DDS ports.
int fly(Mission& m, const RelayOptions& o, double plan_budget_ms) {
  const int relay_count = m.run.fleet.relays;
  // One relay keeps the names "relay", relay/state, relay_samples.csv; relay k of K > 1
  // is "relay<k>" everywhere (topics, participant, step reports, files).
  const std::string self = sim::relay_namespace(o.relay_index, relay_count);
  setup_logging(self);
  install_signal_handlers();
  require_px4_source_for_px4_options(o.px4);
  if (o.px4.px4()) require_px4_mission(m);
  const fs::path airframe = fs::path(m.config.out_dir) / (self + "_airframe.state");  // the simulated airframe's record
  fs::create_directories(m.config.out_dir);
  mission::AirframeFile airframe_file(airframe.string());
  if (airframe_file.unreadable()) {  // (empty: a relay that died before its first step; nothing to resume)
    spdlog::warn("ignoring {}: not an airframe record of this version (one that names its mission run)", airframe.string());
  }
  auto p = join_mission(m, self);
  DdsRelayPorts ports(*p, m, o, self, airframe_file);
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
  s.plan_budget_ms = plan_budget_ms >= 0.0 ? plan_budget_ms : (m.lockstep() ? 0.0 : 500.0 * m.period_s());
  s.autopilot = o.px4.px4();
  s.autopilot_max_age_s = o.px4.max_age_s;
  s.airframe_name = airframe.string();
  s.telemetry_topic = [&m](std::uint32_t id) { return m.topics.telemetry(id); };
  s.plan_topic = [&m, relay_count](std::size_t k) { return m.topics.relay_plan(sim::relay_namespace(static_cast<int>(k), relay_count)); };
  s.radio_topic = m.topics.radio();
  mission::RelayStepper stepper(ports, s, airframe_file.record(), {0, m.config.scenario_id, m.config.seed});
  spdlog::info("domain {}, {} F={} R={:g} km, {} trackers; waiting for the clock", m.config.domain_id, sim::to_string(m.config.algorithm),
               m.config.horizon, m.config.range_m / 1000.0, s.roster.size());
  if (s.plan_budget_ms > 0.0) spdlog::info("planning deadline {:g} ms per step", s.plan_budget_ms);
  int status = cli::kExitOk;
  while (const auto tick = ports.follower().ticks.next([&] { return stepper.idle(); })) {
    const auto end = stepper.step(*tick);
    if (end == mission::RelayStepper::StepEnd::kRadioSilent) status = cli::kExitAborted;
    if (end == mission::RelayStepper::StepEnd::kSignalled) status = signal_exit();
    if (end != mission::RelayStepper::StepEnd::kDone) break;
    ports.follower().reporter.done(tick->step);
  }
  if (status == cli::kExitOk) status = ports.follower().ticks.end_status(true);
  status = stepper.fold_misses(status);
  if (const auto why = airframe_file.close()) {  // (written with pwrite(2): close is where a deferred error shows)
    spdlog::error("cannot close {}: {}: the airframe record may be lost", airframe.string(), *why);
    status = cli::kExitFailure;
  }
  if ((status == cli::kExitOk || status == cli::kExitIncomplete) && stepper.last_step() >= 0) fs::remove(airframe);  // complete: the next one starts fresh
  const fs::path verdicts = fs::path(m.config.out_dir) / (self + "_samples.csv");  // sample verdicts, per tracker
  std::ofstream f(verdicts);
  stepper.write_verdicts(f);
  f.close();
  if (!f) {
    spdlog::error("cannot write {}", verdicts.string());
    status = cli::kExitFailure;
  }
  stepper.say_totals();
  if (auto* autopilot = ports.autopilot()) autopilot->log_summary();
  spdlog::info("{}", stepper.summary(status));
  return ports.follower().finish(status);  // (files closed above)
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The relay UAV of a mission: filter bank + planner; rt/[<ns>/]relay/{state,plan,estimates}.", "uavrelay-relay"};
  MissionOptions mission;
  RelayOptions o;
  std::string out_dir;
  double plan_budget_ms = -1.0;
  add_mission_options(app, mission, argv[0]);
  app.add_option("--deaf-to-relay", o.deaf_to_relay, "testing: drop this relay's plans as they arrive (a relay that cannot hear it)")
      ->group("");
  app.add_option("--relay-index", o.relay_index,
                 "which of the mission's relay.count relays this is (1..K): namespace relay<k> and priority k when K > 1")
      ->check(CLI::Range(1, config::limits::kMaxRelays))
      ->capture_default_str();
  app.add_option("--out", out_dir, "where relay_samples.csv and the airframe record go (default: the mission's out)")
      ->check(cli::kNonEmpty);
  add_px4_options(app, o.px4,
                  "where the relay's own state comes from: sim (it flies its plan exactly) or px4 (its autopilot's "
                  "vehicle_local_position, and the plan goes to the autopilot as setpoints; needs real time and mission.origin)");
  o.px4.px4_only.push_back(
      app.add_option("--setpoint-hz", o.setpoint_hz, "rate of the setpoint stream to PX4 (PX4 needs at least 2 Hz)")
          ->check(cli::in_range(2.0, 1000.0, "Hz"))
          ->capture_default_str());
  app.add_option("--plan-budget-ms", plan_budget_ms,
                 "planning deadline per step in wall milliseconds; past it the relay flies the best plan found so far "
                 "(default: half the step's wall period in real time, none in lockstep; 0: none)")
      ->check(CLI::Range(0.0, 60000.0));
  return cli::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission, argv[0]);
    if (!out_dir.empty()) m.config.out_dir = out_dir;
    if (o.relay_index > m.run.fleet.relays) {
      throw cli::UsageError(fmt::format("--relay-index {}: the mission flies {} relay{} (relay.count)", o.relay_index, m.run.fleet.relays,
                                        m.run.fleet.relays == 1 ? "" : "s"));
    }
    return fly(m, o, plan_budget_ms);
  });
}
