#include "uavrelay/mission/conductor.hpp"
#include "uavrelay/mission/exit_status.hpp"

#include <algorithm>
#include <tuple>

#include <fmt/format.h>

namespace uavrelay::mission {

using Level = ConductorPorts::Level;

namespace {
constexpr double kSayWaitingEvery_s = 10.0;  ///< a slow start-up names whom it waits for this often
}  // namespace

ClockConductor::ClockConductor(ConductorPorts& ports, ConductorSettings settings)
    : ports_(ports), settings_(std::move(settings)), barrier_(settings_.barrier), timing_(settings_.barrier.window) {}

void ClockConductor::log_events() {
  const BarrierSettings& bs = settings_.barrier;
  for (const auto& e : barrier_.take_events()) {
    if (e.kind == BarrierEvent::Kind::kBack) {
      ports_.say(Level::kInfo, fmt::format("{} is back (step {})", e.name, e.step));
    } else {
      const bool infrastructure = bs.infrastructure.count(e.name) != 0;
      ports_.say(Level::kWarning, fmt::format("{} silent for {:.1f} s at step {}: going on without it", e.name,
                                   infrastructure ? std::max(bs.lost_after_s, bs.infrastructure_lost_after_s) : bs.lost_after_s,
                                   e.step));
    }
  }
}

void ClockConductor::drain() {
  reports_.clear();
  ports_.take_reports(reports_);
  const double now = ports_.now_s();
  for (const auto& r : reports_) {
    barrier_.on_done(r.participant, r.step, now);
    timing_.reported(r.participant, r.step, r.received_system_s);
  }
  log_events();
}

std::string ClockConductor::lost_infrastructure() const {
  std::string gone;
  for (const auto& n : barrier_.lost()) {
    if (settings_.barrier.infrastructure.count(n) != 0) gone += (gone.empty() ? "" : ", ") + n;
  }
  return gone;
}

ConductorResult ClockConductor::run() {
  ConductorResult out;
  const auto ended = [&out](ConductorResult::End end) {
    out.end = end;
    return out;
  };
  const auto& s = settings_;
  // Start when everyone is ready (each announces step -1 until the first tick).
  const double started_s = ports_.now_s(), start_deadline = started_s + s.startup_timeout_s;
  double next_said_s = started_s + kSayWaitingEvery_s;
  for (;;) {
    drain();
    const bool settled = ports_.startup_settled();
    ports_.check_peers();
    const auto missing = barrier_.not_ready();
    if (missing.empty() && settled) break;
    if (ports_.stop_requested()) return ended(ConductorResult::End::kSignalled);
    const std::string waiting = missing.empty() ? std::string("the clock's start probes (secure start)")
                                                : fmt::format("{}", fmt::join(missing, ", "));
    ports_.health(ConductorHealth::kStarting, "waiting for " + waiting);
    if (ports_.now_s() >= next_said_s) {  // a slow start says whom it waits for
      ports_.say(Level::kInfo, fmt::format("{} of {} participants ready after {:.0f} s; waiting for {}",
                                           s.barrier.participants.size() - missing.size(), s.barrier.participants.size(),
                                           ports_.now_s() - started_s, waiting));
      next_said_s += kSayWaitingEvery_s;
    }
    if (ports_.now_s() > start_deadline) {
      ports_.say(Level::kError, fmt::format("participants not ready after {:.0f} s: {}; aborting", s.startup_timeout_s, waiting));
      return ended(ConductorResult::End::kAborted);
    }
    ports_.wait(0.02, 0);
  }
  if (s.start_on_command) {  // mission.start: command (a ground station says when)
    ports_.say(Level::kInfo, fmt::format("everyone is ready: waiting for a START command on {} (uavrelay-ctl start)", s.command_topic));
    ports_.health(ConductorHealth::kReady, "waiting for a START command");
    while (!ports_.start_commanded()) {
      drain();
      if (ports_.stop_requested()) return ended(ConductorResult::End::kSignalled);
      ports_.wait(0.05, 0);
    }
  }
  // No settling time: every topic a late match could lose data on is TRANSIENT_LOCAL
  // (ticks, telemetry, truth, relay state), and the relay reports ready only once its
  // VOLATILE writers (estimates, plan) matched the recorder.
  ports_.say(Level::kInfo, fmt::format("{} participants ready after {:.1f} s; {} steps of {:g} s, {}", s.barrier.participants.size(),
                                       ports_.now_s() - started_s, s.steps, s.step_s,
                                s.lockstep ? std::string("lockstep") : fmt::format("real time x{:g}", s.time_scale)));
  std::tie(out.run_id, out.start_utc_ns) = ports_.draw_run();
  const double t_start = ports_.now_s();
  ports_.health(ConductorHealth::kRunning, "");
  std::int64_t k = 0;
  for (; k < s.steps && !ports_.stop_requested(); ++k) {
    ConductorTick tick;
    tick.step = k;
    tick.t_s = static_cast<double>(k) * s.step_s;
    tick.run_id = out.run_id;
    tick.start_utc_ns = out.start_utc_ns;
    // A STOP command makes this step the last: everyone finishes normally.
    out.stopped_by_command = ports_.stop_commanded() && k < s.steps - 1;
    tick.last = k == s.steps - 1 || out.stopped_by_command;
    if (out.stopped_by_command) ports_.say(Level::kInfo, fmt::format("STOP: step {} is the last of {}", k, s.steps));
    if (!ports_.write_tick(tick)) {
      ports_.say(Level::kError, fmt::format("tick {} refused by the middleware: aborting", k));
      out.steps_ticked = k;
      return ended(ConductorResult::End::kTickRefused);
    }
    barrier_.ticked(k, ports_.now_s());
    timing_.ticked(k, ports_.system_s());
    if (s.lockstep) {
      for (;;) {
        drain();
        const auto state = barrier_.poll(ports_.now_s());
        log_events();
        if (state == BarrierState::kAbort) {
          const std::string gone = lost_infrastructure();
          ports_.say(Level::kError, fmt::format("{} lost at step {}: {}; aborting", gone, k,
                                       gone == "radio" ? "the relay cannot know what it hears" : "nothing would be recorded"));
          out.steps_ticked = k + 1;
          return ended(ConductorResult::End::kAborted);
        }
        if (state == BarrierState::kAdvance || ports_.stop_requested()) break;
        ports_.wait(0.02, barrier_.awaiting());  // sleep until the last awaited report
      }
      if (s.max_steps_per_s > 0.0) {  // paced lockstep (demos, tests that act mid-run)
        const double next = t_start + static_cast<double>(k + 1) / s.max_steps_per_s;
        while (ports_.now_s() < next && !ports_.stop_requested()) {
          drain();
          ports_.wait(std::max(0.0, std::min(0.02, next - ports_.now_s())), 0);
        }
      }
    } else {
      // Real time: the next tick goes out on the wall clock whatever the reports say;
      // the barrier is polled for who went silent (going on without them, status 3 at
      // the end) and for a lost recorder (abort, status 4).
      const double next = t_start + static_cast<double>(k + 1) * s.period_s;
      while (ports_.now_s() < next && !ports_.stop_requested()) {
        drain();
        if (barrier_.poll(ports_.now_s()) == BarrierState::kAbort) {
          log_events();
          ports_.say(Level::kError, fmt::format("{} lost at step {}: nothing would be recorded; aborting", lost_infrastructure(), k));
          out.steps_ticked = k + 1;
          return ended(ConductorResult::End::kAborted);
        }
        log_events();
        ports_.wait(std::max(0.0, std::min(0.05, next - ports_.now_s())), 0);
      }
    }
    ports_.stepped(k);
    if (out.stopped_by_command) {
      ++k;
      break;
    }
    if ((k + 1) % std::max<std::int64_t>(1, s.steps / 10) == 0) {
      const double el = ports_.now_s() - t_start;
      ports_.say(Level::kInfo, fmt::format("step {}/{} ({:.0f} steps/s)", k + 1, s.steps, static_cast<double>(k + 1) / std::max(el, 1e-9)));
    }
  }
  out.steps_ticked = k;
  if (ports_.stop_requested()) return ended(ConductorResult::End::kSignalled);
  // Wait (bounded) for the last step's reports so nobody is cut off.
  const double until = ports_.now_s() + s.barrier.lost_after_s;
  while (ports_.now_s() < until && !barrier_.all_done(k - 1)) {
    drain();
    ports_.wait(0.02, 0);
  }
  out.elapsed_s = ports_.now_s() - t_start;
  if (s.lockstep) {
    timing_.finish();
    out.timing = timing_.summary();
  }
  out.ever_lost.assign(barrier_.ever_lost().begin(), barrier_.ever_lost().end());
  ports_.health(ConductorHealth::kFinished,
                out.stopped_by_command ? fmt::format("stopped by command after {} of {} steps", k, s.steps) : "");
  return out;
}

int exit_status(const ConductorResult& r, int signal_status) {
  using End = ConductorResult::End;
  switch (r.end) {
    case End::kSignalled: return signal_status;
    case End::kAborted: return code(ExitStatus::kAborted);
    case End::kTickRefused: return code(ExitStatus::kInternalFailure);
    case End::kFinished: break;
  }
  return r.ever_lost.empty() ? code(ExitStatus::kComplete) : code(ExitStatus::kIncomplete);  // (steps went on without them)
}

std::vector<std::pair<LogLevel, std::string>> finish_lines(const ConductorResult& r) {
  std::vector<std::pair<LogLevel, std::string>> out;
  out.emplace_back(LogLevel::kInfo, fmt::format("finished {} steps in {:.2f} s wall ({:.0f} steps/s)", r.steps_ticked, r.elapsed_s,
                                                static_cast<double>(r.steps_ticked) / std::max(r.elapsed_s, 1e-9)));
  for (const auto& st : r.timing) {
    out.emplace_back(LogLevel::kInfo, fmt::format("step timing: {} {:.3f} ms median, {:.3f} p90, {:.3f} p99, {:.3f} mean over {} steps{}",
                                                  st.kind, st.median_ms, st.p90_ms, st.p99_ms, st.mean_ms, st.steps,
                                                  st.kind == "tick interval" ? "" : " (from the tick to the last report of that kind)"));
  }
  if (!r.ever_lost.empty()) {  // steps went out without them: not a complete run
    out.emplace_back(LogLevel::kWarning,
                     fmt::format("went on without {} at some steps: completed with incomplete steps", fmt::join(r.ever_lost, ", ")));
  }
  return out;
}

}  // namespace uavrelay::mission
