// uavrelay-relay: the relay UAV. On every clock tick it gathers the trackers'
// telemetry through the mission's telemetry gate (libs/mission), fuses it (rejecting
// and counting bad samples), plans with the library planner, publishes its estimates,
// state and plan, and reports the step done. In simulation it flies its own plan and
// keeps the airframe's record so a restarted relay resumes where the airframe is. On
// an airframe (--source px4) it reads its state from its PX4 autopilot and streams the
// plan to it as setpoints (px4_link.hpp). In real time a planning deadline cuts a
// search that would outlast the step: the relay flies the best plan found by then and
// says so (the plan's status, the log). The step is
// mission::RelayStepper's; relay_process.hpp and relay_ports.hpp are its process and
// its Fast DDS side.
#include "relay_process.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"The relay UAV of a mission: filter bank + planner; rt/[<ns>/]relay/{state,plan,estimates}.", "uavrelay-relay"};
  MissionOptions mission;
  RelayOptions o;
  add_mission_options(app, mission, argv[0]);
  add_relay_options(app, o);
  return cli::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission, argv[0]);
    apply_relay_options(m, o);
    const std::string self = sim::relay_namespace(o.relay_index, m.run.fleet.relays);
    setup_logging(self);
    install_signal_handlers();
    DdsRelay relay(m, o, self);
    spdlog::info("domain {}, {} F={} R={:g} km, {} trackers; waiting for the clock", m.config.domain_id, sim::to_string(m.config.algorithm),
                 m.config.horizon, m.config.range_m / 1000.0, m.trajectory.ids.size());
    return relay.run();
  });
}
