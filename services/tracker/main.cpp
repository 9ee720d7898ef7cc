// uavrelay-tracker: one tracker UAV. On every clock tick it publishes its telemetry
// (and, in simulation, its true state), then reports the step done.
#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include "../common/service.hpp"
#include "sensor_source.hpp"
#include "uavrelay/cli/cli.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"One tracker UAV of a mission: telemetry on rt/[<ns>/]tracker<id>/telemetry each step.", "uavrelay-tracker"};
  MissionOptions mission;
  std::uint32_t id = 1;
  std::int64_t die_at = -1;
  app.add_option("--id", id, "tracker id (as in the scenario)")->required();
  add_mission_options(app, mission, argv[0]);
  app.add_option("--crash-after-step", die_at, "testing: crash (SIGKILL itself) after this step")->group("");
  return cli::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission, argv[0]);
    const auto it = std::find(m.trajectory.ids.begin(), m.trajectory.ids.end(), id);
    if (it == m.trajectory.ids.end()) throw CLI::ValidationError("--id", "no tracker " + std::to_string(id) + " in the scenario");
    const std::string name = transport::tracker_namespace(id);
    setup_logging(name);
    install_signal_handlers();
    SimulatedSensors sensors(m.trajectory, static_cast<std::size_t>(it - m.trajectory.ids.begin()),
                             m.run.sensors, m.run.seed);
    auto p = join_mission(m, name);
    auto telemetry = p->writer<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos);
    auto truth = p->writer<msg::SimTruthPubSubType>(m.topics.truth(id), transport::kTelemetryQos);
    StepReporter reporter(*p, m, name);
    transport::WaitLoop loop;
    TickSource ticks(*p, m, reporter, loop, follower_settings(m));
    ControlChannel control(*p, m, name);
    ticks.report_to(control);
    spdlog::info("domain {}, scenario {}, waiting for the clock", m.config.domain_id, m.config.scenario_id);
    std::int64_t step = -1;
    while (const auto tick = ticks.next({})) {
      step = tick->step;
      if (auto s = sensors.sample(step, tick->t_s)) {
        auto out = to_message(*s, step);
        if (!telemetry.write(out)) spdlog::error("telemetry write refused by the middleware (step {})", step);
      }
      if (auto t = sensors.truth(step)) {
        msg::SimTruth st;
        transport::to_stamp(tick->t_s, st.stamp());
        st.t_s(tick->t_s);
        st.step(step);
        st.uav_id(id);
        st.position_m({t->position_m.x(), t->position_m.y(), m.config.scenario.sensors.altitude_m});
        st.velocity_mps({t->velocity_mps.x(), t->velocity_mps.y(), 0.0});
        st.accel_mps2({t->accel_mps2.x(), t->accel_mps2.y(), 0.0});
        if (!truth.write(st)) spdlog::error("truth write refused by the middleware (step {})", step);
      }
      reporter.done(step);
      if (step == die_at) {
        spdlog::warn("crashing after step {} (--crash-after-step)", step);
        kill(getpid(), SIGKILL);
      }
    }
    const int status = ticks.end_status(true);
    if (status == cli::kExitOk || status == cli::kExitIncomplete) spdlog::info("done at step {}", step);
    if (!p->flush(std::chrono::milliseconds(2000))) spdlog::warn("not every reader acknowledged the last samples");
    return status;
  });
}
