#include "uavrelay/mission/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>

#include <fmt/format.h>

#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/mission/roles.hpp"

namespace uavrelay::mission {

namespace {
constexpr int kOk = code(ExitStatus::kComplete);
constexpr int kFailure = code(ExitStatus::kInternalFailure);
constexpr int kUsage = code(ExitStatus::kUsage);
constexpr int kIncomplete = code(ExitStatus::kIncomplete);
constexpr int kAborted = code(ExitStatus::kAborted);
SupervisorAction say(std::string text) { return {SupervisorAction::Kind::kSay, 0, 0, std::move(text)}; }
}  // namespace

Supervisor::Supervisor(std::vector<SupervisedChild> children, SupervisorSettings settings)
    : children_(std::move(children)), settings_(settings), state_(children_.size()) {}

void Supervisor::started(std::size_t i) { state_[i].running = true; }

void Supervisor::stop_all(int signal, double now_s, std::vector<SupervisorAction>& out) {
  for (auto& s : state_) s.restart_at = -1.0;
  out.push_back({SupervisorAction::Kind::kSignalAll, 0, signal, {}});
  phase_ = Phase::kStopping;
  deadline_s_ = now_s + settings_.stop_grace_s;
}

std::vector<SupervisorAction> Supervisor::exited(std::size_t i, int exit_code, const std::string& how, double now_s) {
  std::vector<SupervisorAction> out;
  State& s = state_[i];
  const SupervisedChild& c = children_[i];
  s.running = false;
  s.code = exit_code;
  if (phase_ != Phase::kRunning) return out;
  const bool finished = exit_code == kOk || exit_code == kIncomplete;
  if (c.server) {  // matched processes keep talking peer to peer; new ones cannot discover them
    out.push_back(say(fmt::format("{} died ({}): processes already matched fly on, a restarted one cannot rejoin\n", c.name, how)));
  } else if (exit_code == kUsage) {  // services say 2 only before any work (a refusal)
    out.push_back(say(fmt::format("{} refused to start (exit 2, see its log above): stopping the mission\n", c.name)));
    result_ = kUsage;
    stop_all(SIGTERM, now_s, out);
  } else if (!c.uav && finished) {
    phase_ = Phase::kFinishing;  // the mission is over: the others finish on the last tick
    deadline_s_ = now_s + settings_.finish_grace_s;
  } else if (c.uav && finished) {
    // flew its last step (3: having skipped some); the clock's exit follows
  } else if (!c.uav) {
    out.push_back(say(fmt::format("{} died ({}): the mission cannot go on without it; aborting\n", c.name, how)));
    result_ = kAborted;
    stop_all(SIGTERM, now_s, out);
  } else {
    died_.push_back(c.name);
    if (settings_.restart && s.restarts < settings_.restart_limit) {
      const double backoff = std::min(settings_.max_backoff_s, 0.5 * std::pow(2.0, s.restarts));
      ++s.restarts;
      s.restart_at = now_s + backoff;
      out.push_back(say(fmt::format("{} died ({}): the mission flies on; restarting it in {:.1f} s\n", c.name, how, backoff)));
    } else {
      out.push_back(say(fmt::format("{} died ({}): the mission flies on without it{}\n", c.name, how,
                                    settings_.restart ? fmt::format(" (gave up after {} restarts)", s.restarts) : "")));
    }
  }
  return out;
}

std::vector<SupervisorAction> Supervisor::interrupted(double now_s) {
  std::vector<SupervisorAction> out;
  if (phase_ == Phase::kStopping) return out;
  out.push_back(say("interrupted: stopping every process\n"));
  result_ = kSignalBase + SIGINT;
  stop_all(SIGINT, now_s, out);
  return out;
}

std::vector<SupervisorAction> Supervisor::tick(double now_s) {
  std::vector<SupervisorAction> out;
  if (done_) return out;
  for (std::size_t i = 0; i < state_.size(); ++i) {
    State& s = state_[i];
    if (!s.running && s.restart_at > 0.0 && now_s >= s.restart_at && phase_ == Phase::kRunning) {
      s.restart_at = -1.0;
      out.push_back(say(fmt::format("{}: restarting (restart {} of at most {})\n", children_[i].name, s.restarts,
                                    settings_.restart_limit)));
      out.push_back({SupervisorAction::Kind::kSpawn, i, 0, {}});
    }
  }
  const auto running = [&](bool server) {
    for (std::size_t i = 0; i < state_.size(); ++i) {
      if (state_[i].running && children_[i].server == server) return true;
    }
    return false;
  };
  const bool any = running(false);
  if (!any && running(true)) {
    // The mission's processes are done: stop the discovery server, then end.
    if (!servers_stopped_) {
      out.push_back({SupervisorAction::Kind::kStopServers, 0, SIGTERM, {}});
      servers_stopped_ = true;
      if (phase_ == Phase::kRunning) phase_ = Phase::kFinishing;
      deadline_s_ = std::min(deadline_s_ > 0.0 ? deadline_s_ : now_s + settings_.stop_grace_s, now_s + settings_.stop_grace_s);
    }
  } else if (!any && (phase_ != Phase::kRunning ||
                      std::none_of(state_.begin(), state_.end(), [](const State& s) { return s.restart_at > 0.0; }))) {
    done_ = true;
    return out;
  }
  if (phase_ != Phase::kRunning && now_s > deadline_s_ && !killed_hard_) {
    for (std::size_t i = 0; i < state_.size(); ++i) {
      if (!state_[i].running) continue;
      out.push_back(say(fmt::format("{} did not stop in time: killing it\n", children_[i].name)));
      out.push_back({SupervisorAction::Kind::kKill, i, SIGKILL, {}});
    }
    killed_hard_ = true;
    if (result_ == kOk) result_ = kFailure;
  }
  return out;
}

int Supervisor::result() const {
  // The worst of what happened here, the recorder's and the radio's (0 complete, 3
  // incomplete, 4 aborted), a clock that did not finish (4) and UAV processes that
  // finished having skipped steps (3). A child's signal status is ours (Ctrl-C
  // forwarded, a hard kill) or a death already judged.
  int result = result_;
  for (std::size_t i = 0; i < state_.size(); ++i) {
    const int c = state_[i].code;
    if (c < 0 || c > kAborted) continue;
    const auto role = role_of(children_[i].name);
    if (role == Role::kClock) {
      result = worst_exit(result, c == kIncomplete ? c : (c == 0 ? 0 : kAborted));
    } else if (role && role_spec(*role).infrastructure) {
      result = worst_exit(result, c);
    }
    if (children_[i].uav && c == kIncomplete) result = worst_exit(result, c);
  }
  return result;
}

}  // namespace uavrelay::mission
