// uavrelay-tracker: one tracker UAV. On every clock tick it publishes its telemetry
// (and, in simulation, its true state), then reports the step done.
#include <CLI/CLI.hpp>

#include "../common/service.hpp"
#include "sensor_source.hpp"
#include "uavrelay/tools/cli.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"One tracker UAV of a mission: telemetry on rt/tracker<id>/telemetry each step.", "uavrelay-tracker"};
  MissionOptions mission;
  std::uint32_t id = 1;
  std::int64_t die_at = -1;
  app.add_option("--id", id, "tracker id (as in the scenario)")->required();
  add_mission_options(app, mission);
  app.add_option("--exit-after-step", die_at, "testing: stop abruptly (exit 3) after this step")->group("");
  return tools::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission.file, mission.domain, argv[0]);
    const auto it = std::find(m.trajectory.ids.begin(), m.trajectory.ids.end(), id);
    if (it == m.trajectory.ids.end()) throw CLI::ValidationError("--id", "no tracker " + std::to_string(id) + " in the scenario");
    const std::string name = transport::tracker_namespace(id);
    setup_logging(name);
    install_signal_handlers();
    SimulatedSensors sensors(m.trajectory, static_cast<std::size_t>(it - m.trajectory.ids.begin()),
                             m.config.scenario.sensors, m.run_seed);
    transport::Participant p(participant_settings(m, name));
    auto telemetry = p.writer<msg::TrackerTelemetryPubSubType>(transport::telemetry_topic(id), transport::kTelemetryQos);
    auto truth = p.writer<msg::SimTruthPubSubType>(transport::truth_topic(id), transport::kTelemetryQos);
    StepReporter reporter(p, name);
    transport::WaitLoop loop;
    TickSource ticks(p, reporter, loop);
    spdlog::info("domain {}, scenario {}, waiting for the clock", m.config.domain_id, m.config.scenario_id);
    std::int64_t step = -1;
    const double silence_s = 4.0 * m.config.lease_s + 5.0;
    while (auto tick = ticks.next(step, silence_s)) {
      step = tick->step();
      if (auto s = sensors.sample(step, tick->t_s())) {
        auto out = to_message(*s, step);
        telemetry.write(out);
      }
      if (auto t = sensors.truth(step)) {
        msg::SimTruth st;
        transport::to_stamp(tick->t_s(), st.stamp());
        st.t_s(tick->t_s());
        st.step(step);
        st.uav_id(id);
        st.position_m({t->position_m.x(), t->position_m.y(), m.config.scenario.sensors.altitude_m});
        st.velocity_mps({t->velocity_mps.x(), t->velocity_mps.y(), 0.0});
        st.accel_mps2({t->accel_mps2.x(), t->accel_mps2.y(), 0.0});
        truth.write(st);
      }
      reporter.done(step);
      if (step == die_at) {
        spdlog::warn("exiting abruptly after step {} (--exit-after-step)", step);
        std::_Exit(3);
      }
      if (tick->last()) break;
    }
    spdlog::info("{} at step {}", stop_requested().load() ? "stopped by signal" : "done", step);
    p.flush(std::chrono::milliseconds(2000));  // deliver the last samples before leaving
    return tools::kExitOk;
  });
}
