// uavrelay-radio: the simulated radio of a mission (libs/radio). On every
// clock tick k it decides, for each tracker, whether that tracker's telemetry of step k
// reaches the relay, over how many hops and after how many steps, and publishes the
// decision on rt/[<ns>/]sim/radio (several relays: one decision per relay on
// rt/[<ns>/]sim/radio/relay<k>, the relays forwarding over relay-relay links); the
// relay's telemetry gate drops what is not delivered and holds what is delayed
// (libs/mission/gate.hpp). It decides from the truth (the mission's trajectory, which
// the simulated trackers fly) and the relays' states of step k - 1, exactly as the
// in-process run does (radio::step_deliveries_to_relays), so
// a lockstep mission with a radio gives the in-process trace bit for bit. In real time
// it decides each step as the tick arrives, from the relays' newest states (its wall
// clock: mission::RadioNode). It never
// sends positions, and the recorder stays an observer outside it. The decisions are
// mission::RadioNode's; radio_ports.hpp is its Fast DDS side.
#include "radio_ports.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"The simulated radio of a mission (lockstep or real time): which telemetry reaches the relay (rt/[<ns>/]sim/radio).",
               "uavrelay-radio"};
  MissionOptions mission;
  add_mission_options(app, mission, argv[0]);
  return cli::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission, argv[0]);
    require_radio_mission(m);
    setup_logging("radio");
    install_signal_handlers();
    DdsRadio radio(m);
    spdlog::info("domain {}, radio {} (R {:g} km, link loss {:g}, {} step(s) per hop), {} trackers; waiting for the clock",
                 m.config.domain_id, radio::to_string(m.run.radio.kind), m.run.radio.range_m / 1000.0, m.run.radio.link_loss,
                 m.run.radio.per_hop_delay_steps, m.trajectory.ids.size());
    return radio.run();
  });
}
