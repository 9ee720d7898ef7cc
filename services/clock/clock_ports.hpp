#pragma once
// The clock's side of Fast DDS (mission::ClockConductor's ports), its options and its
// settings from the mission.
#include <CLI/CLI.hpp>

#include <chrono>
#include <random>

#include "../common/observers.hpp"
#include "../common/service.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/mission/conductor.hpp"

namespace uavrelay::services {

struct ClockOptions {
  bool realtime = false;
  double startup_s = 60.0;
  double max_rate = 0.0;
};

inline void add_clock_options(CLI::App& app, ClockOptions& o) {
  app.add_flag("--realtime", o.realtime, "tick on the wall clock instead of lockstep");
  app.add_option("--startup-timeout-s", o.startup_s, "how long to wait for every participant")
      ->capture_default_str()
      ->check(cli::in_range(0.001, config::limits::kMaxWaitS, "s"));
  app.add_option("--max-steps-per-s", o.max_rate, "lockstep: never faster than this (0: as fast as possible)")
      ->check(cli::in_range(0.0, 1e6, "steps/s"));
}

/// The options over the mission (a usage error, status 2, for a pacing real time ignores).
inline void apply_clock_options(Mission& m, const ClockOptions& o) {
  if (o.realtime) m.config.time = config::TimeMode::kRealTime;
  if (!m.lockstep() && o.max_rate > 0.0) {
    throw cli::UsageError("--max-steps-per-s: means nothing in real time (the mission's time_scale paces the clock)");
  }
}

/// The conductor's settings for mission `m`.
inline mission::ConductorSettings clock_settings(const Mission& m, const ClockOptions& o) {
  mission::ConductorSettings cs;
  mission::BarrierSettings& bs = cs.barrier;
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
  cs.steps = static_cast<std::int64_t>(m.trajectory.steps());
  cs.step_s = m.trajectory.step_s;
  cs.lockstep = m.lockstep();
  cs.period_s = m.period_s();
  cs.max_steps_per_s = o.max_rate;
  cs.startup_timeout_s = o.startup_s;
  cs.start_on_command = m.config.start_on_command;
  cs.time_scale = m.config.time_scale;
  cs.command_topic = m.topics.command();
  return cs;
}

// The clock's ports over Fast DDS (mission::ConductorPorts): ticks out, step reports in,
// the control channel, the secure start's probes, the wall and system clocks, the run's
// random identity.
class DdsClockPorts final : public mission::ConductorPorts {
 public:
  explicit DdsClockPorts(const Mission& m)
      : owned_(join_mission(m, "clock")), p_(*owned_), m_(m),
        ticks_(p_.writer<msg::ClockTickPubSubType>(m.topics.clock(), transport::kClockQos)),
        done_(p_.reader<msg::StepDonePubSubType>(m.topics.step_done(), transport::kStepDoneQos, m.step_done_history())),
        control_(p_, m, "clock"), startup_(m, mission::Role::kClock), observers_(p_, m) {
    loop_.attach(done_);
    observers_.watch(ticks_);
    observers_.watch(control_.health_writer());
    // Secure missions: the ticks must reach every participant (a start probe each one
    // acknowledged), their reports this reader. A participant pair that matches nothing
    // is the other side's to fix first: the clock waits longest (mission/roles.hpp).
    const int peers = static_cast<int>(step_reporter_names(m).size());
    startup_.need(ticks_, peers);
    startup_.need(done_, peers);
  }
  /// The way out of a finished mission (services::finish).
  int finish(int status) { return services::finish(p_, control_, observers_, status, "ticks"); }

  bool write_tick(const mission::ConductorTick& t) override {
    msg::ClockTick tick;
    stamp_step(tick, t.t_s, t.step);
    tick.run_id(t.run_id);
    tick.start_utc_ns(t.start_utc_ns);
    tick.last(t.last);
    // Declared observers: each tick acknowledged by every reader before the barrier goes on.
    if (!ticks_.write(tick)) return false;
    observers_.wait_acked(t.step);  // (false: stopped, which the conductor sees next)
    return true;
  }
  void take_reports(std::vector<mission::ConductorReport>& out) override {
    got_.clear();
    received_s_.clear();
    done_.take(got_, received_s_);
    for (std::size_t i = 0; i < got_.size(); ++i) out.push_back({got_[i].participant(), got_[i].step(), received_s_[i]});
  }
  void wait(double max_s, std::size_t awaiting) override {
    loop_.wait(std::chrono::nanoseconds(static_cast<long long>(std::max(0.0, max_s) * 1e9)), std::max<std::size_t>(1, awaiting));
  }
  double now_s() override { return wall_s(); }
  double system_s() override {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }
  std::pair<std::uint64_t, std::int64_t> draw_run() override {
    // The run's identity, carried in every tick: a relay's airframe record of another
    // run (an earlier mission with the same out) is not resumed.
    std::uint64_t run_id = 0;
    for (std::random_device rd; run_id == 0;) run_id = (static_cast<std::uint64_t>(rd()) << 32) | rd();
    const std::int64_t start_utc_ns = utc_now_ns();
    spdlog::info("mission run {:016x}, started {}", run_id, mcap::format_utc(static_cast<std::uint64_t>(start_utc_ns)));
    return {run_id, start_utc_ns};
  }
  bool stop_requested() override { return services::stop_requested().load(); }
  bool startup_settled() override {
    startup_.poll();
    return startup_.settled() && observers_.present();
  }
  void check_peers() override { check_protocol(p_, m_, "clock"); }
  bool start_commanded() override { return control_.start_commanded(); }
  bool stop_commanded() override { return control_.stop_commanded(); }
  void health(mission::ConductorHealth state, const std::string& detail) override {
    namespace H = msg::ProcessHealth_Constants;
    switch (state) {
      case mission::ConductorHealth::kStarting: control_.set(H::STARTING, detail); break;
      case mission::ConductorHealth::kReady: control_.set(H::READY, detail); break;
      case mission::ConductorHealth::kRunning: control_.set(H::RUNNING, detail); break;
      case mission::ConductorHealth::kFinished: control_.set(H::FINISHED, detail); break;
    }
  }
  void stepped(std::int64_t step) override { control_.set_step(step); }
  void say(Level level, const std::string& line) override { log_at(level, line); }

 private:
  std::unique_ptr<transport::Participant> owned_;
  transport::Participant& p_;
  const Mission& m_;
  transport::Writer<msg::ClockTickPubSubType> ticks_;
  transport::Reader<msg::StepDonePubSubType> done_;
  transport::WaitLoop loop_;
  ControlChannel control_;
  StartupMatches startup_;
  Observers observers_;
  std::vector<msg::StepDone> got_;
  std::vector<double> received_s_;
};

}  // namespace uavrelay::services
