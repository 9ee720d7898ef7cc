// uavrelay-tracker: one tracker UAV. On every clock tick it publishes its telemetry
// and its true state (in simulation; from a PX4 autopilot, the autopilot's own
// estimate), then reports the step done.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <signal.h>
#include <unistd.h>

#include "../common/follower.hpp"
#include "px4_source.hpp"
#include "tracker_ports.hpp"
#include "uavrelay/cli/cli.hpp"

using namespace uavrelay;
using namespace uavrelay::services;


int main(int argc, char** argv) {
  CLI::App app{"One tracker UAV of a mission: telemetry on rt/[<ns>/]tracker<id>/telemetry each step.", "uavrelay-tracker"};
  MissionOptions mission;
  std::uint32_t id = 1;
  std::int64_t die_at = -1;
  Px4Options px4_options;
  app.add_option("--id", id, "tracker id (as in the scenario)")->required();
  add_px4_options(app, px4_options,
                  "where the telemetry comes from: sim (the scenario's trajectory and sensors) or px4 (the autopilot's "
                  "vehicle_local_position over uXRCE-DDS; needs real time and mission.origin)");
  add_mission_options(app, mission, argv[0]);
  app.add_option("--crash-after-step", die_at, "testing: crash (SIGKILL itself) after this step")->group("");
  return cli::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission, argv[0]);
    const auto it = std::find(m.trajectory.ids.begin(), m.trajectory.ids.end(), id);
    if (it == m.trajectory.ids.end()) throw CLI::ValidationError("--id", "no tracker " + std::to_string(id) + " in the scenario");
    const std::string name = transport::tracker_namespace(id);
    setup_logging(name);
    install_signal_handlers();
    const bool px4 = px4_options.px4();
    require_px4_source_for_px4_options(px4_options);
    if (px4) require_px4_mission(m);
    auto p = join_mission(m, name);
    std::unique_ptr<mission::SensorSource> sensors;
    Px4Sensors* autopilot = nullptr;
    if (px4) {
      auto a = std::make_unique<Px4Sensors>(*p, id, px4_options.px4_namespace, *m.config.origin,
                                            m.config.scenario.sensors.altitude_m, m.config.time_scale, px4_options.max_age_s);
      spdlog::info("telemetry from PX4: {} (mission origin {:.6f}, {:.6f}, {:.1f} m)", a->topic(), m.config.origin->lat_deg,
                   m.config.origin->lon_deg, m.config.origin->alt_m);
      autopilot = a.get();
      sensors = std::move(a);
    } else {
      sensors = std::make_unique<mission::SimulatedSensors>(m.trajectory, static_cast<std::size_t>(it - m.trajectory.ids.begin()),
                                                            m.run.sensors, m.run.seed);
    }
    DdsTrackerPorts ports(*p, m, id);
    mission::TrackerLoop tracker(*sensors, ports);
    Follower follower(*p, m, name, Role::kTracker);
    // Secure missions: every relay must read the telemetry, the recorder the truth
    // (besides the ticks and reports) before the start, or this process rejoins (one
    // relay matched is not enough: the other would never hear this tracker).
    follower.startup.need(ports.telemetry, std::max(1, m.run.fleet.relays));
    follower.startup.need(ports.truth, 1);
    follower.watch_start();
    spdlog::info("domain {}, scenario {}, waiting for the clock", m.config.domain_id, m.config.scenario_id);
    std::int64_t step = -1;
    const auto idle = [&]() -> std::size_t {
      if (autopilot != nullptr) autopilot->drain();
      return 0;
    };
    while (const auto tick = follower.ticks.next(idle)) {
      step = tick->step;
      if (autopilot != nullptr) autopilot->on_tick(tick->t_s);
      tracker.step(step, tick->t_s);
      follower.reporter.done(step);
      if (step == die_at) {
        spdlog::warn("crashing after step {} (--crash-after-step)", step);
        kill(getpid(), SIGKILL);
      }
    }
    if (autopilot != nullptr) log_px4_summary(autopilot->input(), autopilot->stale_steps());
    const int status = follower.ticks.end_status(true);
    if (status == cli::kExitOk || status == cli::kExitIncomplete) spdlog::info("done at step {}", step);
    return follower.finish(status);
  });
}
