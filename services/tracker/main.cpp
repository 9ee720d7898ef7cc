// uavrelay-tracker: one tracker UAV. On every clock tick it publishes its telemetry
// and its true state (in simulation; from a PX4 autopilot, the autopilot's own
// estimate), then reports the step done. The step is mission::TrackerLoop's;
// tracker_ports.hpp is its Fast DDS side.
#include "tracker_ports.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"One tracker UAV of a mission: telemetry on rt/[<ns>/]tracker<id>/telemetry each step.", "uavrelay-tracker"};
  MissionOptions mission;
  TrackerOptions o;
  add_tracker_options(app, o);
  add_mission_options(app, mission, argv[0]);
  return cli::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission, argv[0]);
    const std::size_t index = tracker_index(m, o.id);
    const std::string name = transport::tracker_namespace(o.id);
    setup_logging(name);
    install_signal_handlers();
    DdsTracker t(m, o, index);
    spdlog::info("domain {}, scenario {}, waiting for the clock", m.config.domain_id, m.config.scenario_id);
    std::int64_t step = -1;
    const int status = t.follower.follow(false, true, [&] { return t.idle(); }, [&](const mission::Tick& tick) -> std::optional<int> {
      step = tick.step;
      t.step(tick);
      return std::nullopt;
    });
    t.after_steps();
    if (status == cli::kExitOk || status == cli::kExitIncomplete) spdlog::info("done at step {}", step);
    return t.follower.finish(status);
  });
}
