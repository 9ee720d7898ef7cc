#pragma once
// What every service that follows the clock (tracker, relay, recorder, radio) holds
// besides its own readers and writers, and its one way out: the step reports, the
// tick source with its wait loop, the control channel (health, commands) and the
// secure start's matches, wired as the mission protocol needs them.
#include <string>

#include "observers.hpp"
#include "service.hpp"
#include "uavrelay/cli/cli.hpp"

namespace uavrelay::services {

class Follower {
 public:
  /// `settings`: the tick source's (follower_settings(m) unless the service restarts
  /// into a run, as a relay does).
  Follower(transport::Participant& p, const Mission& m, const std::string& name, Role role, mission::FollowerSettings settings)
      : participant_(p), reporter(p, m, name), ticks(p, m, reporter, loop, settings), control(p, m, name), startup(m, role),
        observers(p, m) {
    ticks.report_to(control);
    ticks.observe(observers);
    observers.watch(reporter.writer());
    observers.watch(control.health_writer());
  }
  Follower(transport::Participant& p, const Mission& m, const std::string& name, Role role)
      : Follower(p, m, name, role, follower_settings(m)) {}

  /// Call once the service named what its own endpoints need matched (`startup.need`):
  /// the tick source's needs (ticks, step reports) come after them, so a secure start that
  /// stays short names the service's own endpoint first.
  void watch_start() { ticks.watch(startup); }

  /// Sleeps on the wait loop until a sample may have arrived, at most `max_s`; `awaiting`
  /// samples are awaited (the ports' wait of the mission classes).
  void wait(double max_s, std::size_t awaiting) {
    loop.wait(std::chrono::microseconds(static_cast<long>(max_s * 1e6)), awaiting);
  }

  /// The service's loop: `step(tick)` on every tick, `idle()` on every other wake-up (it
  /// drains the service's readers and returns how many samples it still awaits).
  /// `step` returns nothing to go on (the step is reported done when `report_steps`; the
  /// recorder reports rows instead), or the status to end with. Returns that status, or
  /// the tick source's end (end_status(count_gaps)) once the ticks ended.
  template <class Idle, class Step>
  int follow(bool report_steps, bool count_gaps, Idle&& idle, Step&& step) {
    while (const auto tick = ticks.next(idle)) {
      if (const std::optional<int> end = step(*tick)) return *end;
      if (report_steps) {
        if (!observers.wait_acked(tick->step)) return signal_exit();  // (declared observers: each step acknowledged first)
        reporter.done(tick->step);
      }
    }
    return ticks.end_status(count_gaps);
  }

  /// The way out: commands still waiting said and the last health sample out, the
  /// writers flushed. A mission's normal end (0 or 3) leaves the domain by lease and does
  /// not return (leave_by_lease: close files first); any other status is returned.
  int finish(int status, const char* what = "samples") { return services::finish(participant_, control, observers, status, what); }

 private:
  transport::Participant& participant_;

 public:
  transport::WaitLoop loop;
  StepReporter reporter;
  TickSource ticks;
  ControlChannel control;
  StartupMatches startup;
  Observers observers;  ///< declared readers outside the mission: the service watches its data writers
};

}  // namespace uavrelay::services
