#pragma once
// How a participant follows the clock (every service but the clock). Ticks arrive
// in any order and may repeat (the clock's history is TRANSIENT_LOCAL); each step is
// handed out once, in order. A participant that (re)joins a running mission starts
// at the newest tick (stale steps are never replayed), except that tick 0 always
// starts at 0: the mission's first step is never dropped (real time included).
//
// The clock counts as lost only after it has been seen *not alive* (no live or
// matched writer on the clock topic, and no new tick) continuously for
// `clock_lost_after_s` of this participant's own running time: a process that was stopped (SIGSTOP, a suspended VM) and resumes does
// not mistake its own pause for a dead clock, and catches up with the ticks instead.
#include <cstdint>
#include <optional>
#include <vector>

namespace uavrelay::mission {

struct Tick {
  std::int64_t step = 0;
  double t_s = 0.0;   ///< mission time of the step (step * step_s)
  bool last = false;  ///< the mission's last step
  std::uint64_t run_id = 0;  ///< the mission run (ClockTick.run_id; 0: not known)
  std::int64_t start_utc_ns = 0;  ///< the mission's start, ns since the Unix epoch (ClockTick.start_utc_ns)
};

struct FollowerSettings {
  double clock_lost_after_s = 13.0;   ///< not alive this long: the clock is gone
  double startup_timeout_s = 120.0;   ///< no tick at all this long: no clock is running
  double join_window_s = 0.1;         ///< a late joiner collects the clock's history this long
  double ready_period_s = 0.05;       ///< announce readiness this often before the first tick
  double pause_gap_s = 1.0;           ///< polls further apart than this: we were paused
  /// Tick 0 in the history starts at 0 (a fresh start), unless this participant knows
  /// it is restarting in the run the ticks are of (a relay with an airframe record of
  /// run `restarting_in_run`, not 0): then always the newest tick. Ticks of another run
  /// are another mission: a fresh start.
  std::uint64_t restarting_in_run = 0;
};

enum class FollowerEvent {
  kTick,       ///< `tick` is the next step to do
  kWait,       ///< nothing to do yet
  kFinished,   ///< the last tick was handed out: the mission is over
  kClockLost,  ///< the clock died (or never came): abort
};

struct FollowerNext {
  FollowerEvent event = FollowerEvent::kWait;
  Tick tick;
  bool announce_ready = false;  ///< publish "ready" (step -1) now
};

/// How following the clock ended for a process.
enum class FollowEnd {
  kFinished,   ///< the last tick was handed out
  kClockLost,  ///< the clock died or never came
  kSignalled,  ///< a signal or an ABORT command stopped the process
};

/// A follower's exit status (README, "Exit status"): 0 finished, 3 finished having
/// skipped `gaps` > 0 steps (when `count_gaps`: the recorder counts rows instead), 4 the
/// clock lost, `signal_status` (128 + n, or 4 after ABORT) when signalled.
[[nodiscard]] int follow_status(FollowEnd end, std::int64_t gaps, bool count_gaps, int signal_status);

class TickFollower {
 public:
  explicit TickFollower(FollowerSettings settings, double now_s);
  /// A tick as it arrives.
  void offer(const Tick& tick, double now_s);
  /// What to do now; `clock_alive`: the transport sees a live clock writer.
  FollowerNext poll(double now_s, bool clock_alive);

  [[nodiscard]] bool started() const { return started_; }
  /// The last step handed out (-1 before the first).
  [[nodiscard]] std::int64_t current_step() const { return current_; }
  /// The newest step the clock has announced (-1 before any).
  [[nodiscard]] std::int64_t newest_step() const { return newest_; }
  /// Mission time of the newest tick (0 before any).
  [[nodiscard]] double newest_t_s() const { return newest_t_s_; }
  /// Ticks waiting: more than zero after a tick means this participant is behind.
  [[nodiscard]] std::size_t backlog() const { return pending_.size(); }
  /// Steps skipped when (re)joining at the newest tick.
  [[nodiscard]] std::int64_t skipped_on_join() const { return skipped_; }
  /// Steps skipped after the start (ticks this process never saw: it was paused or
  /// too far behind for the clock's history).
  [[nodiscard]] std::int64_t gaps() const { return gaps_; }

 private:
  FollowerSettings settings_;
  std::vector<Tick> pending_;  ///< ascending, all > current_
  bool started_ = false;
  bool finished_ = false;
  std::int64_t current_ = -1;
  std::int64_t newest_ = -1;
  double newest_t_s_ = 0.0;
  double created_s_;
  double first_seen_s_ = -1.0;
  double last_ready_s_ = -1e300;
  double last_poll_s_;
  double not_alive_since_s_ = -1.0;
  std::int64_t skipped_ = 0;
  std::int64_t gaps_ = 0;
};

}  // namespace uavrelay::mission
