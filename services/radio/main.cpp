// uavrelay-radio: the simulated radio of a lockstep mission (libs/radio). On every
// clock tick k it decides, for each tracker, whether that tracker's telemetry of step k
// reaches the relay, over how many hops and after how many steps, and publishes the
// decision on rt/[<ns>/]sim/radio; the relay's telemetry gate drops what is not
// delivered and holds what is delayed (libs/mission/gate.hpp). It decides from the
// truth (the mission's trajectory, which the simulated trackers fly) and the relay's
// state of step k - 1, exactly as the in-process run does (radio::step_deliveries), so
// a lockstep mission with a radio gives the in-process trace bit for bit. It never
// sends positions, and the recorder stays an observer outside it.
#include <CLI/CLI.hpp>
#include <fmt/format.h>


#include "radio_ports.hpp"
#include "uavrelay/mission/radio_node.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/radio/radio.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"The simulated radio of a lockstep mission: which telemetry reaches the relay (rt/[<ns>/]sim/radio).",
               "uavrelay-radio"};
  MissionOptions mission;
  add_mission_options(app, mission, argv[0]);
  return cli::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission, argv[0]);
    if (m.run.radio.kind == radio::RadioKind::kIdeal) {
      throw cli::UsageError("the mission's radio is ideal (network.radio.model): every sample arrives, there is nothing to "
                            "decide; uavrelay-launch starts this process only for disk and fading");
    }
    if (!m.lockstep()) throw cli::UsageError("the simulated radio runs in lockstep missions only");  // (the loader refuses first)
    setup_logging("radio");
    install_signal_handlers();
    const radio::Radio model(m.run.radio);
    auto p = join_mission(m, "radio");
    auto decisions = p->writer<msg::RadioDeliveryPubSubType>(m.topics.radio(), transport::kRadioQos);
    auto relay_state = p->reader<msg::RelayStatePubSubType>(m.topics.relay_state(), transport::kRelayStateQos);
    Follower follower(*p, m, "radio", Role::kRadio);
    follower.loop.attach(relay_state);
    auto& reporter = follower.reporter;
    auto& ticks = follower.ticks;
    auto& startup = follower.startup;
    startup.need(decisions, 1);
    startup.need(relay_state, 1);
    follower.watch_start();
    // The relay must read the decisions from step 0 on.
    ticks.ready_when([&] { return decisions.matched() > 0; });

    DdsRadioPorts ports(follower, relay_state, decisions, std::string(radio::to_string(m.run.radio.kind)));
    // A relay silent this long at one step is deciding from its newest known state (the
    // clock goes on without a lost relay; so does the radio, and says so).
    mission::RadioNode node(ports, model, m.trajectory, m.timings().radio_waits_for_relay_s,
                            m.topics.relay_state(sim::relay_namespace(1, m.run.fleet.relays)));
    spdlog::info("domain {}, radio {} (R {:g} km, link loss {:g}, {} step(s) per hop), {} trackers; waiting for the clock",
                 m.config.domain_id, radio::to_string(m.run.radio.kind), m.run.radio.range_m / 1000.0, m.run.radio.link_loss,
                 m.run.radio.per_hop_delay_steps, m.trajectory.ids.size());
    int status = cli::kExitOk;
    while (const auto tick = ticks.next([&] { return node.idle(); })) {
      const auto end = node.step(*tick);
      if (end == mission::RadioNode::StepEnd::kSignalled) status = signal_exit();
      if (end == mission::RadioNode::StepEnd::kNoRelayState) status = cli::kExitAborted;  // (not an internal error)
      if (end == mission::RadioNode::StepEnd::kRefused) status = cli::kExitFailure;
      if (end != mission::RadioNode::StepEnd::kDone) break;
      reporter.done(tick->step);
    }
    if (status == cli::kExitOk) status = ticks.end_status(true);
    status = node.fold(status);
    spdlog::info("{}", node.summary(status));
    return follower.finish(status, "decisions");
  });
}
