#include "uavrelay/mission/ticks.hpp"

#include <algorithm>

#include "uavrelay/mission/exit_status.hpp"

namespace uavrelay::mission {

TickFollower::TickFollower(FollowerSettings settings, double now_s)
    : settings_(settings), created_s_(now_s), last_poll_s_(now_s) {}

void TickFollower::offer(const Tick& t, double now_s) {
  if (t.step > newest_) {
    newest_ = t.step;
    newest_t_s_ = t.t_s;
    not_alive_since_s_ = -1.0;  // a new tick is proof of life, whatever liveliness says
  }
  if (t.step <= current_) return;  // done already (or a repeat of the history)
  const auto it = std::lower_bound(pending_.begin(), pending_.end(), t.step,
                                   [](const Tick& a, std::int64_t s) { return a.step < s; });
  if (it != pending_.end() && it->step == t.step) return;  // a repeat
  pending_.insert(it, t);
  if (first_seen_s_ < 0.0) first_seen_s_ = now_s;
}

FollowerNext TickFollower::poll(double now_s, bool clock_alive) {
  FollowerNext out;
  // Liveness of the clock, measured only over time this participant was running.
  if (now_s - last_poll_s_ > settings_.pause_gap_s && not_alive_since_s_ >= 0.0) not_alive_since_s_ = now_s;
  last_poll_s_ = now_s;
  if (clock_alive) {
    not_alive_since_s_ = -1.0;
  } else if (not_alive_since_s_ < 0.0) {
    not_alive_since_s_ = now_s;
  }
  if (finished_) {
    out.event = FollowerEvent::kFinished;
    return out;
  }
  if (!started_ && !pending_.empty()) {
    const bool restarting = settings_.restarting_in_run != 0 && pending_.front().run_id == settings_.restarting_in_run;
    if (!restarting && pending_.front().step == 0) {
      started_ = true;  // the mission's start: every step from 0
    } else if (now_s - first_seen_s_ >= settings_.join_window_s) {
      skipped_ = pending_.back().step - pending_.front().step;
      pending_.erase(pending_.begin(), pending_.end() - 1);
      started_ = true;
    }
  }
  if (started_ && !pending_.empty()) {
    out.event = FollowerEvent::kTick;
    out.tick = pending_.front();
    pending_.erase(pending_.begin());
    if (current_ >= 0) gaps_ += out.tick.step - current_ - 1;
    current_ = out.tick.step;
    if (out.tick.last) {
      finished_ = true;
      pending_.clear();
    }
    return out;
  }
  if (!started_ && first_seen_s_ < 0.0) {
    if (now_s - last_ready_s_ >= settings_.ready_period_s) {
      out.announce_ready = true;
      last_ready_s_ = now_s;
    }
    if (now_s - created_s_ > settings_.startup_timeout_s) out.event = FollowerEvent::kClockLost;
    return out;
  }
  if (started_ && not_alive_since_s_ >= 0.0 && now_s - not_alive_since_s_ >= settings_.clock_lost_after_s) {
    out.event = FollowerEvent::kClockLost;
  }
  return out;
}

int follow_status(FollowEnd end, std::int64_t gaps, bool count_gaps, int signal_status) {
  switch (end) {
    case FollowEnd::kSignalled: return signal_status;
    case FollowEnd::kClockLost: return code(ExitStatus::kAborted);
    case FollowEnd::kFinished: break;
  }
  return count_gaps && gaps > 0 ? code(ExitStatus::kIncomplete) : code(ExitStatus::kComplete);
}

}  // namespace uavrelay::mission
