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

#include <map>

#include "../common/service.hpp"
#include "uavrelay/mission/radio_node.hpp"
#include "uavrelay/mission/miss_tally.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/radio/radio.hpp"
#include "uavrelay_msgs/msg/RadioDeliveryPubSubTypes.h"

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
    const auto& roster = m.trajectory.ids;
    auto p = join_mission(m, "radio");
    auto decisions = p->writer<msg::RadioDeliveryPubSubType>(m.topics.radio(), transport::kRadioQos);
    auto relay_state = p->reader<msg::RelayStatePubSubType>(m.topics.relay_state(), transport::kRelayStateQos);
    transport::WaitLoop loop;
    loop.attach(relay_state);
    StepReporter reporter(*p, m, "radio");
    TickSource ticks(*p, m, reporter, loop, follower_settings(m));
    ControlChannel control(*p, m, "radio");
    ticks.report_to(control);
    StartupMatches startup(m, Role::kRadio);
    startup.need(decisions, 1);
    startup.need(relay_state, 1);
    ticks.watch(startup);
    // The relay must read the decisions from step 0 on.
    ticks.ready_when([&] { return decisions.matched() > 0; });

    mission::RadioRelayTrack track;  // the relay's positions by step, and what each step is decided from
    const auto drain = [&]() -> std::size_t {
      ticks.drain();
      std::vector<msg::RelayState> got;
      relay_state.take(got);
      for (const auto& s : got) track.on_relay_state(s.step(), radio::Vec2(s.position_m()[0], s.position_m()[1]));
      return 0;
    };
    spdlog::info("domain {}, radio {} (R {:g} km, link loss {:g}, {} step(s) per hop), {} trackers; waiting for the clock",
                 m.config.domain_id, radio::to_string(m.run.radio.kind), m.run.radio.range_m / 1000.0, m.run.radio.link_loss,
                 m.run.radio.per_hop_delay_steps, roster.size());
    // A relay silent this long at one step is deciding from its newest known state (the
    // clock goes on without a lost relay; so does the radio, and says so).
    const double relay_wait_s = m.timings().radio_waits_for_relay_s;
    long undelivered = 0, delivered = 0, delayed = 0;
    std::int64_t step = -1;
    int status = cli::kExitOk;
    while (const auto tick = ticks.next(drain)) {
      step = tick->step;
      // The relay's position of step k - 1 (mission::RadioRelayTrack), waited for.
      const double deadline = wall_s() + relay_wait_s;
      while (!track.ready(step) && wall_s() < deadline && !stop_requested().load()) {
        loop.wait(std::chrono::milliseconds(20), 1);
        drain();
      }
      if (stop_requested().load()) {
        status = signal_exit();
        break;
      }
      const auto basis = track.basis(step);
      if (!basis) {  // nothing to decide from: the mission cannot go on with this radio (aborted, not an internal error)
        spdlog::error("step {}: no relay state heard at all within {:g} s ({}): aborting", step, relay_wait_s,
                      m.topics.relay_state(sim::relay_namespace(1, m.run.fleet.relays)));
        status = cli::kExitAborted;
        break;
      }
      if (basis->stale && mission::log_nth(track.stale_steps())) {
        spdlog::warn("step {}: no relay state of step {} within {:g} s: deciding from its state of step {} (#{})", step,
                     step - 1, relay_wait_s, basis->from_step, track.stale_steps());
      }
      const radio::Vec2 relay_before = basis->relay_m;
      const auto d = radio::step_deliveries(model, step, relay_before, m.trajectory.positions_at(static_cast<std::size_t>(step)));
      msg::RadioDelivery out;
      transport::to_stamp(tick->t_s, out.stamp());
      out.t_s(tick->t_s);
      out.step(step);
      out.model(std::string(radio::to_string(m.run.radio.kind)));
      for (std::size_t i = 0; i < d.size(); ++i) {
        out.uav_ids().push_back(roster[i]);
        out.delivered().push_back(d[i].delivered);
        out.hops().push_back(d[i].hops);
        out.delay_steps().push_back(d[i].delay_steps);
        undelivered += d[i].delivered ? 0 : 1;
        delivered += d[i].delivered ? 1 : 0;
        delayed += d[i].delivered && d[i].delay_steps > 0 ? 1 : 0;
      }
      if (!decisions.write(out)) throw std::runtime_error(fmt::format("step {}: decision write refused by the middleware", step));
      reporter.done(step);
    }
    if (status == cli::kExitOk) status = ticks.end_status(true);
    // Decisions from an older relay state are not the run's radio: the mission is complete
    // only if none was (status 3 says how many, as the relay's own incomplete steps do).
    if (status == cli::kExitOk && track.stale_steps() > 0) status = cli::kExitIncomplete;
    spdlog::info("{} at step {}: {} samples delivered ({} delayed), {} not delivered{}", mission::describe_exit(status), step,
                 delivered, delayed, undelivered,
                 track.stale_steps() > 0 ? fmt::format("; {} steps decided from an older relay state", track.stale_steps()) : "");
    control.close();  // commands still waiting said, the last health sample out (flushed below)
    if (!p->flush(std::chrono::milliseconds(2000))) spdlog::warn("not every reader acknowledged the last decisions");
    if (status == cli::kExitOk || status == cli::kExitIncomplete) leave_by_lease(status);
    return status;
  });
}
