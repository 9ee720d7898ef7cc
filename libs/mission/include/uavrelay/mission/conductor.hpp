#pragma once
// The clock's loop as a class over typed ports and an injected clock (uavrelay-clock
// is its Fast DDS wiring; tests drive it with in-memory ports and simulated time): wait
// until every participant is ready (and, with mission.start: command, for START), then
// tick each step: in lockstep once the barrier lets the next tick go (StepBarrier), in
// real time on the wall clock; a STOP command makes the current step the last; a lost
// infrastructure process aborts. What happened comes back as log lines (said to the
// ports) and a typed result the service turns into its exit status.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "uavrelay/mission/log_level.hpp"
#include "uavrelay/mission/barrier.hpp"
#include "uavrelay/mission/step_timing.hpp"

namespace uavrelay::mission {

/// One tick of the clock topic (ClockTick).
struct ConductorTick {
  std::int64_t step = 0;
  double t_s = 0.0;
  bool last = false;
  std::uint64_t run_id = 0;
  std::int64_t start_utc_ns = 0;
};

/// A participant's StepDone report (step -1: ready), with its reception time on the
/// system clock (the middleware's stamp).
struct ConductorReport {
  std::string participant;
  std::int64_t step = 0;
  double received_system_s = 0.0;
};

/// The clock's health as uavrelay-ctl shows it.
enum class ConductorHealth { kStarting, kReady, kRunning, kFinished };

/// What the clock reads and writes, and its time.
class ConductorPorts {
 public:
  virtual ~ConductorPorts() = default;
  [[nodiscard]] virtual bool write_tick(const ConductorTick& tick) = 0;  ///< false: the middleware refused it
  virtual void take_reports(std::vector<ConductorReport>& out) = 0;
  /// Sleeps until a report may have arrived, at most `max_s` (wall); `awaiting` reports
  /// are awaited (0: any).
  virtual void wait(double max_s, std::size_t awaiting) = 0;
  [[nodiscard]] virtual double now_s() = 0;     ///< monotonic wall seconds
  [[nodiscard]] virtual double system_s() = 0;  ///< the system clock (the reports' reception stamps)
  /// The run's identity, drawn once everyone is ready: a random id and the UTC start
  /// (nanoseconds), carried in every tick.
  [[nodiscard]] virtual std::pair<std::uint64_t, std::int64_t> draw_run() = 0;
  [[nodiscard]] virtual bool stop_requested() = 0;  ///< a signal asked the process to stop
  // Start-up and the control channel.
  [[nodiscard]] virtual bool startup_settled() = 0;  ///< secure start: every start probe acknowledged (polls)
  virtual void check_peers() = 0;                    ///< throws when a peer speaks another protocol
  [[nodiscard]] virtual bool start_commanded() = 0;
  [[nodiscard]] virtual bool stop_commanded() = 0;
  virtual void health(ConductorHealth state, const std::string& detail) = 0;
  virtual void stepped(std::int64_t step) = 0;  ///< the step's tick went and its wait is over
  using Level = LogLevel;
  virtual void say(Level level, const std::string& line) = 0;
};

struct ConductorSettings {
  BarrierSettings barrier;
  std::int64_t steps = 0;
  double step_s = 2.0;
  bool lockstep = true;
  double period_s = 2.0;           ///< real time: wall seconds per step
  double max_steps_per_s = 0.0;    ///< lockstep: never faster (0: as fast as possible)
  double startup_timeout_s = 60.0;
  bool start_on_command = false;   ///< mission.start: command
  double time_scale = 1.0;         ///< real time's speed-up (for the log)
  std::string command_topic;       ///< where START comes from (for the log)
};

struct ConductorResult {
  enum class End {
    kFinished,        ///< every step ticked (or up to a STOP), the last reports waited for
    kSignalled,       ///< stop_requested(): the process stops on its signal
    kAborted,         ///< infrastructure lost, or nobody ready within the start-up timeout
    kTickRefused,     ///< the middleware refused a tick
  };
  End end = End::kFinished;
  std::int64_t steps_ticked = 0;
  bool stopped_by_command = false;
  std::uint64_t run_id = 0;                ///< the run's identity (0: never started)
  std::int64_t start_utc_ns = 0;
  double elapsed_s = 0.0;                  ///< from the first tick
  std::vector<std::string> ever_lost;      ///< went on without them at some step
  std::vector<StepTiming::Stage> timing;   ///< lockstep: where each step's time went
};

/// The clock's exit status for `r` (README, "Exit status"): `signal_status` after a
/// signal (128 + n; 4 after an ABORT command), 4 aborted, 1 a refused tick, 3 when some
/// steps went on without a participant, else 0.
[[nodiscard]] int exit_status(const ConductorResult& r, int signal_status);

/// What the clock says at the end of a mission it finished (End::kFinished): the steps
/// and the rate, where the lockstep steps' time went, and whom it went on without.
[[nodiscard]] std::vector<std::pair<LogLevel, std::string>> finish_lines(const ConductorResult& r);

class ClockConductor {
 public:
  ClockConductor(ConductorPorts& ports, ConductorSettings settings);
  /// Runs the mission to its end.
  ConductorResult run();

 private:
  void drain();
  void log_events();
  [[nodiscard]] std::string lost_infrastructure() const;

  ConductorPorts& ports_;
  ConductorSettings settings_;
  StepBarrier barrier_;
  StepTiming timing_;
  std::vector<ConductorReport> reports_;
};

}  // namespace uavrelay::mission
