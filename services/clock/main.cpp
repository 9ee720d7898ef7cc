// uavrelay-clock: the simulation's conductor (the mission protocol's step barrier,
// libs/mission). Lockstep (default): tick k goes out when every live participant
// reported step k - 1 done, so the mission runs as fast as the slowest participant
// and deterministically. Real time: ticks follow the wall clock scaled by
// --time-scale and nobody is waited for.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <random>
#include <thread>

#include "../common/service.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/mission/barrier.hpp"
#include "uavrelay/mission/step_timing.hpp"
#include "uavrelay/sim/fleet.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"Lockstep / real-time clock of a simulated mission (rt/[<ns>/]sim/clock).", "uavrelay-clock"};
  MissionOptions mission;
  bool realtime = false;
  double startup_s = 60.0;
  double max_rate = 0.0;
  add_mission_options(app, mission, argv[0]);
  app.add_flag("--realtime", realtime, "tick on the wall clock instead of lockstep");
  app.add_option("--startup-timeout-s", startup_s, "how long to wait for every participant")
      ->capture_default_str()
      ->check(cli::in_range(0.001, config::limits::kMaxWaitS, "s"));
  app.add_option("--max-steps-per-s", max_rate, "lockstep: never faster than this (0: as fast as possible)")
      ->check(cli::in_range(0.0, 1e6, "steps/s"));
  return cli::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission, argv[0]);
    if (realtime) {
      m.config.time = config::TimeMode::kRealTime;
      config::check_radio_time(m.config);
    }
    const bool lockstep = m.lockstep();
    if (!lockstep && max_rate > 0.0) {
      throw cli::UsageError("--max-steps-per-s: means nothing in real time (the mission's time_scale paces the clock)");
    }
    setup_logging("clock");
    install_signal_handlers();
    auto p = join_mission(m, "clock");
    auto ticks = p->writer<msg::ClockTickPubSubType>(m.topics.clock(), transport::kClockQos);
    auto done = p->reader<msg::StepDonePubSubType>(m.topics.step_done(), transport::kStepDoneQos, m.step_done_history());
    transport::WaitLoop loop;
    loop.attach(done);
    ControlChannel control(*p, m, "clock");
    namespace H = msg::ProcessHealth_Constants;

    mission::BarrierSettings bs;
    bs.participants = step_reporter_names(m);
    // Infrastructure (mission/roles.hpp): the recorder, and a simulated radio, without
    // whose decisions the relay cannot know what it hears.
    for (const auto& name : bs.participants) {
      if (const auto role = mission::role_of(name); role && mission::role_spec(*role).infrastructure) bs.infrastructure.insert(name);
    }
    // The chain tracker -> relay -> recorder fits in the wait before anyone is lost;
    // infrastructure (recorder, radio) is waited for twice as long: losing it aborts
    // the mission, and while a killed relay restarts the recorder waits up to two
    // leases per step for it (mission/timings.hpp).
    const mission::ProtocolTimings timings = m.timings();
    bs.lost_after_s = timings.clock_declares_lost_s;
    bs.infrastructure_lost_after_s = timings.clock_declares_infrastructure_lost_s;
    bs.window = m.config.lockstep_window;
    mission::StepBarrier barrier(bs);
    const auto log_events = [&] {
      for (const auto& e : barrier.take_events()) {
        if (e.kind == mission::BarrierEvent::Kind::kBack) {
          spdlog::info("{} is back (step {})", e.name, e.step);
        } else {
          const bool infrastructure = bs.infrastructure.count(e.name) != 0;
          spdlog::warn("{} silent for {:.1f} s at step {}: going on without it", e.name,
                       infrastructure ? std::max(bs.lost_after_s, bs.infrastructure_lost_after_s) : bs.lost_after_s, e.step);
        }
      }
    };
    const auto lost_infrastructure = [&] {
      std::string gone;
      for (const auto& n : barrier.lost()) gone += bs.infrastructure.count(n) != 0 ? (gone.empty() ? "" : ", ") + n : "";
      return gone;
    };
    // Where each step's time goes (mission::StepTiming): the reports' reception times,
    // stamped by the middleware on this host's system clock, against the tick's.
    mission::StepTiming timing(bs.window);
    const auto system_s = [] {
      return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    };
    const auto drain = [&] {
      std::vector<msg::StepDone> got;
      std::vector<double> received_s;
      done.take(got, received_s);
      for (std::size_t i = 0; i < got.size(); ++i) {
        barrier.on_done(got[i].participant(), got[i].step(), wall_s());
        timing.reported(got[i].participant(), got[i].step(), received_s[i]);
      }
      log_events();
    };
    // Secure missions: the ticks must reach every participant (a start probe each one
    // acknowledged), their reports this reader. A participant pair that matches nothing
    // is the other side's to fix first: the clock waits longest (startup_watch_settings).
    StartupMatches startup(m, Role::kClock);
    startup.need(ticks, static_cast<int>(bs.participants.size()));
    startup.need(done, static_cast<int>(bs.participants.size()));
    // Start when everyone is ready (each announces step -1 until the first tick).
    const double start_deadline = wall_s() + startup_s;
    for (;;) {
      drain();
      startup.poll();
      check_protocol(*p, m, "clock");
      const auto missing = barrier.not_ready();
      if (missing.empty() && startup.settled()) break;
      if (stop_requested().load()) return signal_exit();
      const std::string waiting = missing.empty() ? std::string("the clock's start probes (secure start)")
                                                  : fmt::format("{}", fmt::join(missing, ", "));
      control.set(H::STARTING, "waiting for " + waiting);
      if (wall_s() > start_deadline) {
        spdlog::error("participants not ready after {:.0f} s: {}; aborting", startup_s, waiting);
        return cli::kExitAborted;
      }
      loop.wait(std::chrono::milliseconds(20));
    }
    if (m.config.start_on_command) {  // mission.start: command (a ground station says when)
      spdlog::info("everyone is ready: waiting for a START command on {} (uavrelay-ctl start)", m.topics.command());
      control.set(H::READY, "waiting for a START command");
      while (!control.start_commanded()) {
        drain();
        if (stop_requested().load()) return signal_exit();
        loop.wait(std::chrono::milliseconds(50));
      }
    }
    // No settling time: every topic a late match could lose data on is TRANSIENT_LOCAL
    // (ticks, telemetry, truth, relay state), and the relay reports ready only once its
    // VOLATILE writers (estimates, plan) matched the recorder.
    const auto steps = static_cast<std::int64_t>(m.trajectory.steps());
    const double step_s = m.trajectory.step_s;
    const double period_s = m.period_s();
    spdlog::info("{} participants ready; {} steps of {:g} s, {}", bs.participants.size(), steps, step_s,
                 lockstep ? "lockstep" : fmt::format("real time x{:g}", m.config.time_scale));
    // The run's identity, carried in every tick: a relay's airframe record of another
    // run (an earlier mission with the same out) is not resumed.
    std::uint64_t run_id = 0;
    for (std::random_device rd; run_id == 0;) run_id = (static_cast<std::uint64_t>(rd()) << 32) | rd();
    const std::int64_t start_utc_ns = utc_now_ns();
    spdlog::info("mission run {:016x}, started {}", run_id, mcap::format_utc(static_cast<std::uint64_t>(start_utc_ns)));
    const double t_start = wall_s();
    control.set(H::RUNNING);
    std::int64_t k = 0;
    bool stopped_by_command = false;
    for (; k < steps && !stop_requested().load(); ++k) {
      msg::ClockTick tick;
      const double t = static_cast<double>(k) * step_s;
      transport::to_stamp(t, tick.stamp());
      tick.t_s(t);
      tick.step(k);
      tick.run_id(run_id);
      tick.start_utc_ns(start_utc_ns);
      // A STOP command makes this step the last: everyone finishes normally.
      stopped_by_command = control.stop_commanded() && k < steps - 1;
      tick.last(k == steps - 1 || stopped_by_command);
      if (stopped_by_command) spdlog::info("STOP: step {} is the last of {}", k, steps);
      if (!ticks.write(tick)) {
        spdlog::error("tick {} refused by the middleware: aborting", k);
        return cli::kExitFailure;
      }
      barrier.ticked(k, wall_s());
      timing.ticked(k, system_s());
      if (lockstep) {
        for (;;) {
          drain();
          const auto state = barrier.poll(wall_s());
          log_events();
          if (state == mission::BarrierState::kAbort) {
            const std::string gone = lost_infrastructure();
            spdlog::error("{} lost at step {}: {}; aborting", gone, k,
                          gone == "radio" ? "the relay cannot know what it hears" : "nothing would be recorded");
            return cli::kExitAborted;
          }
          if (state == mission::BarrierState::kAdvance || stop_requested().load()) break;
          loop.wait(std::chrono::milliseconds(20), barrier.awaiting());  // sleep until the last awaited report
        }
        if (max_rate > 0.0) {  // paced lockstep (demos, tests that act mid-run)
          const double next = t_start + static_cast<double>(k + 1) / max_rate;
          while (wall_s() < next && !stop_requested().load()) {
            drain();
            loop.wait(std::chrono::nanoseconds(static_cast<long long>(std::max(0.0, std::min(0.02, next - wall_s())) * 1e9)));
          }
        }
      } else {
        // Real time: the next tick goes out on the wall clock whatever the reports say;
        // the barrier is polled for who went silent (going on without them, status 3 at
        // the end) and for a lost recorder (abort, status 4).
        const double next = t_start + static_cast<double>(k + 1) * period_s;
        while (wall_s() < next && !stop_requested().load()) {
          drain();
          if (barrier.poll(wall_s()) == mission::BarrierState::kAbort) {
            log_events();
            spdlog::error("{} lost at step {}: nothing would be recorded; aborting", lost_infrastructure(), k);
            return cli::kExitAborted;
          }
          log_events();
          loop.wait(std::chrono::nanoseconds(static_cast<long long>(std::max(0.0, std::min(0.05, next - wall_s())) * 1e9)));
        }
      }
      control.set_step(k);
      if (stopped_by_command) {
        ++k;
        break;
      }
      if ((k + 1) % std::max<std::int64_t>(1, steps / 10) == 0) {
        const double el = wall_s() - t_start;
        spdlog::info("step {}/{} ({:.0f} steps/s)", k + 1, steps, static_cast<double>(k + 1) / std::max(el, 1e-9));
      }
    }
    if (stop_requested().load()) {
      spdlog::info("stopped by {} after {} steps", stop_cause(), k);
      return signal_exit();
    }
    // Wait (bounded) for the last step's reports so nobody is cut off.
    const double until = wall_s() + bs.lost_after_s;
    while (wall_s() < until && !barrier.all_done(k - 1)) {
      drain();
      loop.wait(std::chrono::milliseconds(20));
    }
    const double el = wall_s() - t_start;
    spdlog::info("finished {} steps in {:.2f} s wall ({:.0f} steps/s)", k, el, static_cast<double>(k) / std::max(el, 1e-9));
    if (lockstep) {
      timing.finish();
      for (const auto& st : timing.summary()) {
        spdlog::info("step timing: {} {} ms median, {} p90, {} p99, {} mean over {} steps{}", st.kind,
                     fmt::format("{:.3f}", st.median_ms), fmt::format("{:.3f}", st.p90_ms), fmt::format("{:.3f}", st.p99_ms),
                     fmt::format("{:.3f}", st.mean_ms), st.steps,
                     st.kind == "tick interval" ? "" : " (from the tick to the last report of that kind)");
      }
    }
    control.set(H::FINISHED, stopped_by_command ? fmt::format("stopped by command after {} of {} steps", k, steps) : "");
    control.close();  // commands still waiting said, the last health sample out (flushed below)
    if (!p->flush(std::chrono::milliseconds(2000))) spdlog::warn("not every reader acknowledged the last ticks");
    if (!barrier.ever_lost().empty()) {  // steps went out without them: not a complete run
      spdlog::warn("went on without {} at some steps: completed with incomplete steps", fmt::join(barrier.ever_lost(), ", "));
      leave_by_lease(cli::kExitIncomplete);
    }
    leave_by_lease(cli::kExitOk);
  });
}
