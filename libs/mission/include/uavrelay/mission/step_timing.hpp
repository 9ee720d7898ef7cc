#pragma once
// Where a lockstep step's wall time goes, as the clock sees it: for each step, the time
// from the tick going out to the last report of each kind of participant (the slowest
// tracker, the relays, the recorder, the radio), and the time between ticks. Kept in
// histograms of 5 % wide bins (no per-step storage: a mission may have 10^7 steps), so
// the quantiles are within 5 %. The clock logs the summary at the end of a lockstep
// mission (scripts/bench-scale reads it). Times are passed in (no clock reads).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace uavrelay::mission {

/// A histogram of durations from 1 µs to about 1000 s in bins 5 % wide.
class DurationHistogram {
 public:
  void add(double seconds);
  [[nodiscard]] std::size_t count() const { return count_; }
  /// The q-quantile (0..1) in seconds, the geometric middle of its bin; 0 when empty.
  [[nodiscard]] double quantile(double q) const;
  [[nodiscard]] double mean() const { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }

 private:
  static constexpr int kBins = 430;  // 1.05^430 ≈ 1.3e9: 1 µs .. 1300 s
  std::array<std::size_t, kBins> bins_{};
  std::size_t count_ = 0;
  double sum_ = 0.0;
};

/// The kind of a participant by its name: "tracker<id>" -> "trackers", "relay<k>" ->
/// "relays", others as they are ("recorder", "radio").
[[nodiscard]] std::string participant_kind(const std::string& name);

class StepTiming {
 public:
  /// `window`: the lockstep window (reports older than a few windows are complete).
  explicit StepTiming(int window = 1) : settle_steps_(4 * std::max(1, window) + 4) {}
  /// Tick `step` went out at `t_s` (wall seconds).
  void ticked(std::int64_t step, double t_s);
  /// `participant` reported `step` done at `t_s` (its reception time at the clock).
  void reported(const std::string& participant, std::int64_t step, double t_s);
  /// Counts every step still open (call once at the end).
  void finish();
  struct Stage {
    std::string kind;     ///< "trackers", "relays", "recorder", "radio", or "tick interval"
    std::size_t steps;    ///< steps counted
    double median_ms, p90_ms, p99_ms, mean_ms;
  };
  /// Tick to the last report of each kind, then the interval between ticks.
  [[nodiscard]] std::vector<Stage> summary() const;

 private:
  void settle(std::int64_t before);
  std::size_t settle_steps_;
  struct Open {
    double tick_s = 0.0;
    std::map<std::string, double> last_report_s;  ///< per kind
  };
  std::map<std::int64_t, Open> open_;
  std::map<std::string, DurationHistogram> to_report_;
  DurationHistogram interval_;
  double last_tick_s_ = -1.0;
};

}  // namespace uavrelay::mission
