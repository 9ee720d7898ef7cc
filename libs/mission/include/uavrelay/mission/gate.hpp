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
// With a simulated radio (`radio`: uavrelay-radio, libs/radio) the relay hears only
// what the radio delivers: decide() gives, per step, which trackers' samples of that
// step reach the relay and after how many steps. A sample not delivered is dropped
// (kNotDelivered: an event, not a refusal); a delivered one is held until its arrival
// step and fused there; at each step the gate waits exactly for the samples due then
// (a tracker with none due is not waited for, and not lost). "Heard at step k" means
// a sample arriving at step k was fused at k, as in the in-process run
// (sim::run_online), so lockstep missions with a radio give its trace bit for bit.
// Without a radio every sample arrives at its own step.
//
// Hooks: `expect` (a tracker not expected at a step is not waited for) and the relay
// namespace in the caller's topic names (several relays).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/radio/radio.hpp"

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
  /// Deliveries are decided by a simulated radio (decide()); a sample waits for its
  /// step's decision before it can be fused.
  bool radio = false;
};

struct IncomingSample {
  UavId topic_id = 0;      ///< the tracker whose topic it came on
  std::int64_t step = 0;   ///< the step the sender says it belongs to
  estimation::TelemetrySample sample;
};

enum class GateVerdict { kQueued, kWrongId, kFutureStep, kFutureStamp, kUnknownTopic, kNotDelivered };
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
  /// The radio's decision of step `step`, one delivery per roster tracker (radio mode):
  /// queued samples of that step not delivered are dropped, the others get their
  /// arrival step. A second decision of the same step is ignored (returns false).
  bool decide(std::int64_t step, const std::vector<radio::Delivery>& deliveries);
  /// Whether the radio's decision of `step` is known (always true without a radio).
  [[nodiscard]] bool decided(std::int64_t step) const;
  /// Samples dropped because the radio did not deliver them.
  [[nodiscard]] long undelivered() const { return undelivered_; }

  /// Transport liveliness of a tracker's writer (false: it died or left).
  void set_alive(UavId id, bool alive);

  /// Starts step `step` at `now_s`; `behind`: a newer tick is already waiting, so
  /// nobody is waited for (the relay catches up instead of falling further behind).
  void begin_step(std::int64_t step, double now_s, bool behind);
  /// True when every expected tracker not lost has sent this step (radio: every sample
  /// due at this step arrived), or the wait is over (those still missing are lost from
  /// now on). Radio: never before the step's decision is known.
  bool ready(double now_s);

  /// Fuses this step's samples (and older ones that came late) through `fuse_one`,
  /// in fusion order; later ones stay queued. Returns, in roster order, whether a
  /// sample of this very step was accepted (recorded per step and tracker).
  std::vector<bool> fuse(
      const std::function<estimation::SampleVerdict(const IncomingSample&)>& fuse_one);

  /// In roster order, after fuse(): whether a sample due at this step did not arrive in
  /// time to be fused at it (without a radio: the tracker's own sample of this step;
  /// with one: a sample the radio delivered for this step). A tracker not expected at
  /// this step, or whose sample the radio dropped, is not missed. Lockstep makes a miss
  /// an incomplete step (the in-process run had that sample); in real time it is an
  /// event (the sample may come later and is fused late).
  [[nodiscard]] const std::vector<bool>& missed() const { return missed_; }
  [[nodiscard]] bool lost(UavId id) const;
  /// Samples the current step still waits for (one per tracker not lost, expected and
  /// not yet heard at this step): how many arrivals the relay may sleep through.
  [[nodiscard]] std::size_t awaiting() const;
  std::vector<GateEvent> take_events();
  [[nodiscard]] std::int64_t step() const { return step_; }
  [[nodiscard]] std::size_t queued() const;
  [[nodiscard]] const GateSettings& settings() const { return settings_; }

 private:
  struct Queued {
    IncomingSample in;
    std::optional<std::int64_t> arrival_step;  ///< unknown until the radio decided
  };
  struct Tracker {
    /// The newest step offered. Both modes: "heard at all" for the liveliness rule; without
    /// a radio also whether this step's sample is in (missing()).
    std::int64_t newest_step = -1;
    bool lost = false;
    bool alive = true;
    std::vector<Queued> queue;
    /// Radio: the step each decided sample arrives at (nullopt: not delivered), until
    /// that sample is fused or dropped.
    std::map<std::int64_t, std::optional<std::int64_t>> arrival;
  };
  [[nodiscard]] bool expected(UavId id) const;
  /// Samples due at the current step that have not arrived yet (radio mode); without a
  /// radio, 1 while this step's sample is missing.
  [[nodiscard]] std::size_t missing(const Tracker& t) const;

  GateSettings settings_;
  std::map<UavId, Tracker> trackers_;
  std::vector<GateEvent> events_;
  std::int64_t step_ = -1;
  double deadline_s_ = 0.0;
  std::set<std::int64_t> decided_;  ///< radio: steps decided (pruned behind the current step)
  std::vector<bool> missed_;        ///< of the last fuse(), roster order
  long undelivered_ = 0;
};

}  // namespace uavrelay::mission
