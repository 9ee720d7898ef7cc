// Following the clock: the step reports and the tick source over the library's TickFollower.
#include "service.hpp"

#include "observers.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "uavrelay/cli/cli.hpp"
#include "uavrelay/sim/fleet.hpp"

namespace uavrelay::services {

StepReporter::StepReporter(transport::Participant& p, const Mission& m, std::string name)
    : writer_(p.writer<msg::StepDonePubSubType>(m.topics.step_done(), transport::kStepDoneQos, m.step_done_history())), name_(std::move(name)) {}

void StepReporter::done(std::int64_t step) {
  msg::StepDone d;
  d.participant(name_);
  d.step(step);
  if (!writer_.write(d)) spdlog::error("step_done write refused by the middleware (step {})", step);
}

mission::FollowerSettings follower_settings(const Mission& m) {
  mission::FollowerSettings f;
  f.clock_lost_after_s = m.timings().follower_declares_clock_lost_s;
  // Readiness is announced by every participant until the first tick. Above 40
  // participants (more than 36 trackers) it slows down with the fleet, to about 40
  // announcements a second in all at the clock: at 64 trackers 20 a second each (1300 a
  // second of reliable samples) kept the clock's and the relay's discovery from
  // finishing within a minute (docs/performance.md, "Swarm scale").
  const std::size_t reporters = mission::step_reporters(m.fleet);
  if (reporters > 40) f.ready_period_s = 0.05 * static_cast<double>(reporters) / 2.0;
  return f;
}


TickSource::TickSource(transport::Participant& p, const Mission& m, StepReporter& reporter, transport::WaitLoop& loop,
                       mission::FollowerSettings settings)
    : reader_(p.reader<msg::ClockTickPubSubType>(m.topics.clock(), transport::kClockQos)),
      participant_(p),
      mission_(m),
      reporter_(reporter),
      loop_(loop),
      follower_(settings, wall_s()),
      settings_lost_s_(settings.clock_lost_after_s) {
  loop_.attach(reader_);
}

void TickSource::watch(StartupMatches& startup) {
  startup_ = &startup;
  startup.need(reader_, 1);
  reporter_.need_clock(startup);
}

void TickSource::drain() {
  std::vector<msg::ClockTick> got;
  reader_.take(got);
  for (const auto& t : got) {
    const mission::Tick tick{t.step(), t.t_s(), t.last(), t.run_id(), t.start_utc_ns()};
    if (!first_) first_ = tick;
    follower_.offer(tick, wall_s());
  }
}

std::optional<mission::Tick> TickSource::next(const std::function<std::size_t()>& idle) {
  for (;;) {
    if (stop_requested().load()) {
      spdlog::info("stopped by {} after step {}", stop_cause(), follower_.current_step());
      end_ = mission::FollowEnd::kSignalled;
      signal_status_ = signal_exit();
      if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::STOPPING, stop_cause());
      return std::nullopt;
    }
    drain();
    const std::size_t awaited = idle ? idle() : 0;
    const std::int64_t before = follower_.current_step();
    if (startup_ != nullptr && before < 0) startup_->poll();
    if (before < 0) check_protocol(participant_, mission_, reporter_.name());  // until the start: one protocol
    // Alive by its writer's liveliness, or still matched (a starved machine can let a
    // 2 s liveliness lease lapse; a dead clock is also unmatched after the 3 s
    // participant lease).
    const auto n = follower_.poll(wall_s(), reader_.alive_writers() > 0 || reader_.matched() > 0);
    if (n.announce_ready && (!ready_ || ready_()) && (startup_ == nullptr || startup_->settled()) &&
        (observers_ == nullptr || observers_->present())) {
      reporter_.done(-1);
      if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::READY);
    }
    switch (n.event) {
      case mission::FollowerEvent::kTick:
        if (control_ != nullptr) {
          if (before < 0) control_->set(msg::ProcessHealth_Constants::RUNNING);
          control_->set_step(before);
        }
        if (before < 0 && n.tick.step > 0) {  // started (or restarted) while the mission flies
          spdlog::info("joined the running mission at step {}", n.tick.step);
        }
        if (before >= 0 && n.tick.step > before + 1) {
          spdlog::warn("rejoined at step {} ({} steps were flown without this process)", n.tick.step, n.tick.step - before - 1);
        }
        return n.tick;
      case mission::FollowerEvent::kFinished:
        end_ = mission::FollowEnd::kFinished;
        if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::FINISHED);
        return std::nullopt;
      case mission::FollowerEvent::kClockLost:
        spdlog::error("the clock is gone (not alive for {:.0f} s) after step {}: aborting", settings_lost_s_, before);
        end_ = mission::FollowEnd::kClockLost;
        if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::STOPPING, "the clock is gone");
        return std::nullopt;
      case mission::FollowerEvent::kWait: break;
    }
    // Before the first tick: wake on anything (readiness, history). Then: the tick,
    // or the last of what `idle` still waits for, whichever comes first.
    loop_.wait(std::chrono::milliseconds(20), follower_.started() ? std::max<std::size_t>(1, awaited) : 1);
  }
}

int TickSource::end_status(bool count_gaps) const {
  const int status = mission::follow_status(end_, follower_.gaps(), count_gaps, signal_status_);
  if (end_ == mission::FollowEnd::kFinished && status == cli::kExitIncomplete) {
    spdlog::warn("{} steps were skipped by this process: completed with incomplete steps", follower_.gaps());
  }
  return status;
}

}  // namespace uavrelay::services
