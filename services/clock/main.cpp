// uavrelay-clock: the simulation's conductor. Lockstep (default): tick k goes out
// when every live participant reported step k - 1 done, so the mission runs as fast
// as the slowest participant and deterministically. Real time: ticks follow the wall
// clock scaled by --time-scale and nobody is waited for.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <map>
#include <set>
#include <thread>

#include "../common/service.hpp"
#include "uavrelay/tools/cli.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"Lockstep / real-time clock of a simulated mission (rt/sim/clock).", "uavrelay-clock"};
  MissionOptions mission;
  double time_scale = 0.0;
  bool realtime = false;
  double startup_s = 60.0;
  double max_rate = 0.0;
  add_mission_options(app, mission);
  app.add_flag("--realtime", realtime, "tick on the wall clock instead of lockstep");
  app.add_option("--time-scale", time_scale, "real time: simulated seconds per wall second (implies --realtime)")
      ->check(tools::kPositive);
  app.add_option("--startup-timeout-s", startup_s, "how long to wait for every participant")->capture_default_str();
  app.add_option("--max-steps-per-s", max_rate, "lockstep: never faster than this (0: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  return tools::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission.file, mission.domain, argv[0]);
    if (time_scale > 0.0) {
      m.config.time_scale = time_scale;
      realtime = true;
    }
    if (realtime) m.config.time = config::TimeMode::kRealTime;
    const bool lockstep = m.config.time == config::TimeMode::kLockstep;
    setup_logging("clock");
    install_signal_handlers();
    transport::Participant p(participant_settings(m, "clock"));
    auto ticks = p.writer<msg::ClockTickPubSubType>(transport::kClockTopic, transport::kClockQos);
    auto done = p.reader<msg::StepDonePubSubType>(transport::kStepDoneTopic, transport::kStepDoneQos);
    transport::WaitLoop loop;
    loop.attach(done.condition());

    std::set<std::string> expected{"relay", "recorder"};
    for (auto id : m.trajectory.ids) expected.insert(transport::tracker_namespace(id));
    std::map<std::string, std::int64_t> last_done;  // newest step each participant reported
    std::set<std::string> lost;
    const auto drain = [&] {
      std::vector<msg::StepDone> got;
      done.take(got);
      for (const auto& d : got) {
        auto [it, fresh] = last_done.emplace(d.participant(), d.step());
        if (!fresh) it->second = std::max(it->second, d.step());
        if (lost.erase(d.participant()) > 0) spdlog::info("{} is back (step {})", d.participant(), d.step());
      }
    };
    // Start when everyone is ready (each announces step -1 until the first tick).
    const double start_deadline = wall_s() + startup_s;
    for (;;) {
      drain();
      std::vector<std::string> missing;
      for (const auto& e : expected)
        if (!last_done.count(e)) missing.push_back(e);
      if (missing.empty()) break;
      if (stop_requested().load()) return tools::kExitOk;
      if (wall_s() > start_deadline) {
        spdlog::error("participants not ready after {:.0f} s: {}", startup_s, fmt::join(missing, ", "));
        return tools::kExitFailure;
      }
      loop.wait(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let every pair finish matching
    const auto steps = static_cast<std::int64_t>(m.trajectory.steps());
    const double step_s = m.trajectory.step_s;
    const double period_s = step_s / m.config.time_scale;
    spdlog::info("{} participants ready; {} steps of {:g} s, {}", expected.size(), steps, step_s,
                 lockstep ? "lockstep" : fmt::format("real time x{:g}", m.config.time_scale));
    const double t_start = wall_s();
    std::int64_t k = 0;
    for (; k < steps && !stop_requested().load(); ++k) {
      msg::ClockTick tick;
      const double t = static_cast<double>(k) * step_s;
      transport::to_stamp(t, tick.stamp());
      tick.t_s(t);
      tick.step(k);
      tick.last(k == steps - 1);
      ticks.write(tick);
      if (lockstep) {
        double waiting_since = wall_s();
        for (;;) {
          drain();
          bool all = true;
          for (const auto& e : expected) {
            if (lost.count(e)) continue;
            const auto it = last_done.find(e);
            if (it == last_done.end() || it->second < k) all = false;
          }
          if (all || stop_requested().load()) break;
          // The relay waits up to one lease for a dead tracker, the recorder up to two
          // for the relay: give the chain three before declaring anyone lost.
          if (wall_s() - waiting_since > 3.0 * m.config.lease_s) {
            for (const auto& e : expected) {
              const auto it = last_done.find(e);
              if (!lost.count(e) && (it == last_done.end() || it->second < k)) {
                lost.insert(e);
                spdlog::warn("{} silent for {:.1f} s at step {}: going on without it", e, 3.0 * m.config.lease_s, k);
              }
            }
            break;
          }
          loop.wait(std::chrono::milliseconds(2));
        }
        if (max_rate > 0.0) {  // paced lockstep (demos, tests that act mid-run)
          const double next = t_start + static_cast<double>(k + 1) / max_rate;
          while (wall_s() < next && !stop_requested().load()) {
            drain();
            loop.wait(std::chrono::milliseconds(1));
          }
        }
      } else {
        const double next = t_start + static_cast<double>(k + 1) * period_s;
        while (wall_s() < next && !stop_requested().load()) {
          drain();
          loop.wait(std::chrono::nanoseconds(static_cast<long long>(std::max(0.0, std::min(0.05, next - wall_s())) * 1e9)));
        }
      }
      if ((k + 1) % std::max<std::int64_t>(1, steps / 10) == 0) {
        const double el = wall_s() - t_start;
        spdlog::info("step {}/{} ({:.0f} steps/s)", k + 1, steps, static_cast<double>(k + 1) / std::max(el, 1e-9));
      }
    }
    // Wait (bounded) for the last step's reports so nobody is cut off.
    const double until = wall_s() + m.config.lease_s;
    while (wall_s() < until) {
      drain();
      bool all = true;
      for (const auto& e : expected) all = all && (lost.count(e) || (last_done.count(e) && last_done[e] >= k - 1));
      if (all) break;
      loop.wait(std::chrono::milliseconds(5));
    }
    const double el = wall_s() - t_start;
    spdlog::info("{} {} steps in {:.2f} s wall ({:.0f} steps/s)", stop_requested().load() ? "stopped after" : "finished",
                 k, el, static_cast<double>(k) / std::max(el, 1e-9));
    p.flush(std::chrono::milliseconds(2000));  // deliver the last samples before leaving
    return tools::kExitOk;
  });
}
