// uavrelay-clock: the simulation's conductor (the mission protocol's step barrier,
// libs/mission). Lockstep (default): tick k goes out when every live participant
// reported step k - 1 done, so the mission runs as fast as the slowest participant
// and deterministically. Real time: ticks follow the wall clock scaled by
// --time-scale and nobody is waited for. The conductor is mission::ClockConductor;
// clock_ports.hpp is its Fast DDS side.
#include "clock_ports.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"Lockstep / real-time clock of a simulated mission (rt/[<ns>/]sim/clock).", "uavrelay-clock"};
  MissionOptions mission;
  ClockOptions o;
  add_mission_options(app, mission, argv[0]);
  add_clock_options(app, o);
  return cli::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission, argv[0]);
    apply_clock_options(m, o);
    setup_logging("clock");
    install_signal_handlers();
    DdsClockPorts ports(m);
    mission::ClockConductor conductor(ports, clock_settings(m, o));
    const mission::ConductorResult r = conductor.run();
    const bool signalled = r.end == mission::ConductorResult::End::kSignalled;
    const int status = mission::exit_status(r, signalled ? signal_exit() : 0);
    if (signalled && r.run_id != 0) spdlog::info("stopped by {} after {} steps", stop_cause(), r.steps_ticked);
    if (r.end != mission::ConductorResult::End::kFinished) return status;
    for (const auto& [level, line] : mission::finish_lines(r)) log_at(level, line);
    return ports.finish(status);  // (0 or 3: leaves by lease)
  });
}
