#pragma once
// The relay's telemetry gate: which trackers to wait for at each step, when one is
// lost and when it is back, which samples are refused before any filter sees them,
// and the order of fusion (roster order, each tracker's samples in step order: the
// in-process engine's order, so lockstep runs are exact).
//
// Refused at arrival (each counted by the caller, none blocks later genuine samples):
//  - a sample whose uav_id is not the id of the topic it came on (kWrongId),
//  - a step index beyond the newest tick + `future_step_tolerance` (kFutureStep),
//  - a stamp later than the newest tick's mission time + `future_stamp_tolerance_s`
//    (kFutureStamp): one such sample would otherwise make every later genuine sample
//    "out of order" in the filter.
// A lost tracker is not waited for until a sample of it arrives again; "lost" is an
// event (out of range is normal in the field), not an incomplete recording.
//
// Hooks: `expect` (the radio model: a tracker out of the network is not waited for)
// and the relay namespace in the caller's topic names (several relays).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "uavrelay/estimation/filter_bank.hpp"

namespace uavrelay::mission {

using estimation::UavId;

struct GateSettings {
  std::vector<UavId> roster;
  double wait_s = 2.0;                    ///< longest wait per step for a tracker not known lost
  double future_stamp_tolerance_s = 2.0;  ///< clocks of different computers disagree a little
  /// How far a genuine sample's step can be ahead of the relay's newest tick: a
  /// tracker may see tick k + 1 before the relay does (1); in lockstep with a window
  /// of W steps, a tracker can be up to W ticks ahead of the relay (set it to W).
  std::int64_t future_step_tolerance = 1;
  /// Whether telemetry of `id` is expected at `step` (default: always).
  std::function<bool(UavId, std::int64_t)> expect;
};

struct IncomingSample {
  UavId topic_id = 0;      ///< the tracker whose topic it came on
  std::int64_t step = 0;   ///< the step the sender says it belongs to
  estimation::TelemetrySample sample;
};

enum class GateVerdict { kQueued, kWrongId, kFutureStep, kFutureStamp, kUnknownTopic };
[[nodiscard]] const char* to_string(GateVerdict v);
/// The filter-bank verdict a refusal is counted as in relay_samples.csv.
[[nodiscard]] estimation::SampleVerdict counted_as(GateVerdict v);

struct GateEvent {
  enum class Kind { kLostSilent, kLostLiveliness, kBack } kind;
  UavId id;
  std::int64_t step;
};

class TelemetryGate {
 public:
  explicit TelemetryGate(GateSettings settings);

  /// A sample as it arrives; the newest tick known bounds step and stamp.
  GateVerdict offer(const IncomingSample& s, std::int64_t newest_tick, double newest_tick_t_s);
  /// Transport liveliness of a tracker's writer (false: it died or left).
  void set_alive(UavId id, bool alive);

  /// Starts step `step` at `now_s`; `behind`: a newer tick is already waiting, so
  /// nobody is waited for (the relay catches up instead of falling further behind).
  void begin_step(std::int64_t step, double now_s, bool behind);
  /// True when every expected tracker not lost has sent this step, or the wait is
  /// over (those still missing are lost from now on).
  bool ready(double now_s);

  /// Fuses this step's samples (and older ones that came late) through `fuse_one`,
  /// in fusion order; later ones stay queued. Returns, in roster order, whether a
  /// sample of this very step was accepted (recorded per step and tracker).
  std::vector<bool> fuse(
      const std::function<estimation::SampleVerdict(const IncomingSample&)>& fuse_one);

  [[nodiscard]] bool lost(UavId id) const;
  /// Samples the current step still waits for (one per tracker not lost, expected and
  /// not yet heard at this step): how many arrivals the relay may sleep through.
  [[nodiscard]] std::size_t awaiting() const;
  std::vector<GateEvent> take_events();
  [[nodiscard]] std::int64_t step() const { return step_; }
  [[nodiscard]] std::size_t queued() const;

 private:
  struct Tracker {
    std::int64_t newest_step = -1;
    bool lost = false;
    bool alive = true;
    std::vector<IncomingSample> queue;
  };
  [[nodiscard]] bool expected(UavId id) const;

  GateSettings settings_;
  std::map<UavId, Tracker> trackers_;
  std::vector<GateEvent> events_;
  std::int64_t step_ = -1;
  double deadline_s_ = 0.0;
};

}  // namespace uavrelay::mission
