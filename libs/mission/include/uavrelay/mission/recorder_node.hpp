#pragma once
// The recorder's loop as a class over typed ports and an injected clock (uavrelay-recorder
// is its Fast DDS wiring, with the trace file and the MCAP recordings; the mission
// harness drives it in memory): every step of the mission handed out once, in order, by
// the step collector, made a trace row as the in-process run makes it (collected_row),
// and given to the ports; at the end every step up to the last tick collected (each
// waits at most its wait), the relays' last plans waited for when they are recorded,
// and on an abnormal end the steps the clock announced still written, marked. What
// happened comes back as log lines (said to the ports), the rows, and the status.
#include <cstdint>
#include <string>
#include <vector>

#include "uavrelay/mission/log_level.hpp"
#include "uavrelay/mission/collected_row.hpp"
#include "uavrelay/mission/collector.hpp"
#include "uavrelay/mission/ticks.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/sim/run.hpp"

namespace uavrelay::mission {

/// A relay's plan as the recorder sees it (it is not part of a row).
struct PlanSeen {
  std::size_t relay = 0;  ///< 0-based, the collector's relay order
  std::int64_t step = 0;
  double compute_ms = 0.0;
};

/// What arrived since the last take.
struct RecorderInput {
  std::vector<TruthIn> truth;
  std::vector<RelayStateIn> states;
  std::vector<EstimateIn> estimates;
  std::vector<PlanSeen> plans;
};

class RecorderPorts {
 public:
  virtual ~RecorderPorts() = default;
  [[nodiscard]] virtual double now_s() = 0;  ///< monotonic wall seconds
  [[nodiscard]] virtual bool stop_requested() = 0;
  /// The status a stop request ends with (128 + the signal, or 4 after ABORT).
  [[nodiscard]] virtual int stop_status() = 0;
  /// Takes every sample waiting (without blocking).
  virtual void take(RecorderInput& in) = 0;
  /// Takes waiting ticks (without blocking); the newest step announced (-1: none).
  [[nodiscard]] virtual std::int64_t newest_tick() = 0;
  /// Sleeps until a sample may have arrived, at most `max_s`; `awaiting` samples awaited.
  virtual void wait(double max_s, std::size_t awaiting) = 0;
  /// One row, in step order (the trace line, the viewer's step, the step report).
  virtual void write_row(const sim::TraceRow& row) = 0;
  using Level = LogLevel;
  virtual void say(Level level, const std::string& line) = 0;
};

struct RecorderSettings {
  CollectorSettings collector;
  const mobility::Trajectory* truth = nullptr;  ///< the mission's (where a truth sample did not come)
  double uncertainty_k_s = 10.0;                ///< the relays' k (estimate radii k |v|)
  double range_m = 100000.0;
  bool plans_recorded = false;                  ///< the plans are recorded (MCAP): the last ones are waited for
  double last_plan_wait_s = 2.0;
  bool late_columns = false;                    ///< real time: the trace's tracker<i>_late columns (collected_row)
};

class RecorderNode {
 public:
  RecorderNode(RecorderPorts& ports, RecorderSettings settings);

  /// Between ticks: takes what came, hands out every step that is complete or whose wait
  /// ran out. Returns how many samples the next row still waits for.
  std::size_t collect();
  /// A tick (the clock announced `tick.step`).
  void on_tick(const Tick& tick);
  /// After the tick source ended with `end_status` (0: the last tick came): the end of
  /// the recording, as above. Returns the status so far (a stop while collecting: its
  /// status); recording_status() folds the rows' marks in.
  int finish(int end_status);
  /// 3 when a row is marked or the recording lacks data (a relay's last plan), else `status`.
  [[nodiscard]] int status(int status) const;

  /// The recording's totals (summary.csv), from every row written (sim::RunTally).
  [[nodiscard]] sim::RunSummary summary() const { return tally_.summary(plan_ms_); }
  [[nodiscard]] long late() const { return collector_.late(); }

 private:
  void write(const CollectedStep& c);
  void take();

  RecorderPorts& ports_;
  RecorderSettings settings_;
  StepCollector collector_;
  sim::RowAssembler assembler_;
  sim::RunTally tally_;
  std::vector<double> plan_ms_;  ///< every relay step's planning time (8 bytes a step: the median needs them all)
  std::vector<std::int64_t> last_plan_step_;
  std::int64_t last_step_ = -1;
  bool recording_incomplete_ = false;
  long incomplete_logged_ = 0;
};

}  // namespace uavrelay::mission
