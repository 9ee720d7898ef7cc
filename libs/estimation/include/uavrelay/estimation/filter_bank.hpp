#pragma once
// A bank of Kalman filters keyed by UAV id, fed by telemetry samples that may be
// late, repeated or corrupt. Bad samples are outcomes, not exceptions: each one is
// rejected with a reason, counted, and never touches a filter.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include "uavrelay/estimation/kalman.hpp"

namespace uavrelay::estimation {

using UavId = std::uint32_t;

/// One telemetry sample as the relay receives it (ENU, SI). `stamp_s` is the
/// sender's measurement time on the mission clock, not the arrival time.
struct TelemetrySample {
  UavId id = 0;
  double stamp_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 accel_mps2 = Vec3::Zero();
};

/// What the bank did with a sample.
enum class SampleVerdict {
  kInitialized,        ///< first sample of this id: filter started from it
  kFused,              ///< predicted to the stamp and updated
  kRejectedNonFinite,  ///< a NaN or infinite stamp, position, velocity or acceleration
  kRejectedImplausible,///< finite but outside the plausibility limits (position, speed, acceleration, |stamp|)
  kRejectedUnknownId,  ///< id not in the configured roster
  kRejectedDuplicate,  ///< same stamp as the last fused sample of this id
  kRejectedOutOfOrder, ///< older than the last fused sample of this id
  kRejectedInnovation, ///< inconsistent with the filter's prediction (innovation gate)
  kReinitialized,      ///< gated `innovation_reset_after` times in a row, or after a gap of more than max_gap_s: filter restarted from it
  kRejectedFutureStamp,///< (relay gate) stamped later than the mission time
  kRejectedFutureStep, ///< (relay gate) a step index beyond the current step
  kReacquired,         ///< a stale track (nothing fused for more than stale_after_s) whose sample the gate would refuse: filter restarted from it
};
inline constexpr std::size_t kSampleVerdictCount = 12;

[[nodiscard]] std::string_view to_string(SampleVerdict v);
[[nodiscard]] inline bool accepted(SampleVerdict v) {
  return v == SampleVerdict::kInitialized || v == SampleVerdict::kFused || v == SampleVerdict::kReinitialized ||
         v == SampleVerdict::kReacquired;
}

/// Counts of verdicts, indexed by SampleVerdict.
struct SampleCounters {
  std::array<long, kSampleVerdictCount> by_verdict{};
  void add(SampleVerdict v) { ++by_verdict[static_cast<std::size_t>(v)]; }
  [[nodiscard]] long count(SampleVerdict v) const { return by_verdict[static_cast<std::size_t>(v)]; }
  [[nodiscard]] long rejected() const;
  [[nodiscard]] long accepted_count() const;
};

/// Plausibility limits and the optional roster of known ids.
struct FilterBankSettings {
  KalmanModel model;
  double max_speed_mps = 150.0;          ///< faster than any fixed-wing UAV we model
  double max_accel_mps2 = 100.0;         ///< ~10 g
  double max_abs_position_m = 1.0e7;     ///< 10 000 km from the ENU origin
  double max_abs_stamp_s = 1.0e9;        ///< ~32 years of mission time either side of 0
  /// A sample this much later than the last fused one restarts its filter
  /// (kReinitialized) instead of predicting across the gap: an hour-old estimate says
  /// nothing, and a prediction over a huge gap overflows the covariance (found by
  /// tests/fuzz/fuzz_telemetry).
  double max_gap_s = 3600.0;
  std::optional<std::set<UavId>> roster; ///< when set, other ids are rejected
  /// Innovation gate: a sample whose normalised innovation squared
  /// nu^T S^-1 nu (6 degrees of freedom, nu = z - x_pred, S = P_pred + R) exceeds this
  /// is rejected. 0 turns the gate off. Default: chi-square(6) upper tail ~ 1e-12, so
  /// genuine samples are never gated, a jump of ~15 sigma is.
  double innovation_gate_nis = 70.0;
  /// Recovery: after this many gated samples in a row, the filter restarts from the
  /// next one (a tracker whose position truly jumped is not locked out forever).
  int innovation_reset_after = 3;
  /// A track is stale once nothing of it has been fused for more than this long (5
  /// samples of the 2 s telemetry missed: an outage, not a lost packet). A stale
  /// track's prediction has crossed manoeuvres nobody saw (the published trackers turn
  /// 15 degrees every 128 s, and one turn unseen puts a genuine sample ~9 m/s off the
  /// predicted velocity, far outside the gate), so its next plausible sample that the
  /// gate would refuse restarts the filter at once (kReacquired) instead of being
  /// refused innovation_reset_after times. A sample the gate passes is fused as ever.
  /// 0: never stale (every gap is gated, as before 2026-12-25).
  double stale_after_s = 10.0;
};

class FilterBank {
 public:
  explicit FilterBank(FilterBankSettings settings) : settings_(std::move(settings)) {}

  /// Validates, then initializes or fuses the sample (predict to its stamp with the
  /// previous sample's acceleration, then update). Never throws for bad data.
  SampleVerdict ingest(const TelemetrySample& sample);
  /// Counts a sample refused before the bank saw it (the relay's gate).
  void reject(UavId id, SampleVerdict verdict);

  /// The filter of one id, if it has been initialized.
  [[nodiscard]] const KalmanFilter* filter(UavId id) const;
  /// Stamp of the last fused sample of one id.
  [[nodiscard]] std::optional<double> last_stamp_s(UavId id) const;

  /// The estimate of `id` predicted to time t_s (>= its last stamp) with zero
  /// acceleration; nullopt for an id with no filter yet.
  [[nodiscard]] std::optional<Estimate> estimate_at(UavId id, double t_s) const;

  [[nodiscard]] const SampleCounters& counters() const { return total_; }
  [[nodiscard]] SampleCounters counters(UavId id) const;
  [[nodiscard]] std::set<UavId> ids() const;
  [[nodiscard]] const FilterBankSettings& settings() const { return settings_; }

 private:
  struct Entry {
    KalmanFilter filter;
    double last_stamp_s;
    Vec3 last_accel_mps2;
    int gated_in_a_row = 0;
  };
  SampleVerdict classify(const TelemetrySample& s) const;

  FilterBankSettings settings_;
  std::map<UavId, Entry> entries_;
  std::map<UavId, SampleCounters> per_id_;
  SampleCounters total_;
};

}  // namespace uavrelay::estimation
