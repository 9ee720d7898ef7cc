#include "uavrelay/estimation/filter_bank.hpp"

#include <cmath>
#include <numeric>

namespace uavrelay::estimation {

std::string_view to_string(SampleVerdict v) {
  switch (v) {
    case SampleVerdict::kInitialized: return "initialized";
    case SampleVerdict::kFused: return "fused";
    case SampleVerdict::kRejectedNonFinite: return "rejected_non_finite";
    case SampleVerdict::kRejectedImplausible: return "rejected_implausible";
    case SampleVerdict::kRejectedUnknownId: return "rejected_unknown_id";
    case SampleVerdict::kRejectedDuplicate: return "rejected_duplicate";
    case SampleVerdict::kRejectedOutOfOrder: return "rejected_out_of_order";
    case SampleVerdict::kRejectedInnovation: return "rejected_innovation";
    case SampleVerdict::kReinitialized: return "reinitialized";
    case SampleVerdict::kRejectedFutureStamp: return "rejected_future_stamp";
    case SampleVerdict::kRejectedFutureStep: return "rejected_future_step";
    case SampleVerdict::kReacquired: return "reacquired";
  }
  return "unknown";
}

long SampleCounters::accepted_count() const {
  return count(SampleVerdict::kInitialized) + count(SampleVerdict::kFused) + count(SampleVerdict::kReinitialized) +
         count(SampleVerdict::kReacquired);
}

long SampleCounters::rejected() const {
  return std::accumulate(by_verdict.begin(), by_verdict.end(), 0L) - accepted_count();
}

SampleVerdict FilterBank::classify(const TelemetrySample& s) const {
  if (!std::isfinite(s.stamp_s) || !s.position_m.allFinite() || !s.velocity_mps.allFinite() ||
      !s.accel_mps2.allFinite()) {
    return SampleVerdict::kRejectedNonFinite;
  }
  if (s.position_m.cwiseAbs().maxCoeff() > settings_.max_abs_position_m ||
      s.velocity_mps.norm() > settings_.max_speed_mps ||
      s.accel_mps2.norm() > settings_.max_accel_mps2 || std::abs(s.stamp_s) > settings_.max_abs_stamp_s) {
    return SampleVerdict::kRejectedImplausible;
  }
  if (settings_.roster && !settings_.roster->contains(s.id)) {
    return SampleVerdict::kRejectedUnknownId;
  }
  const auto it = entries_.find(s.id);
  if (it == entries_.end()) return SampleVerdict::kInitialized;
  if (s.stamp_s == it->second.last_stamp_s) return SampleVerdict::kRejectedDuplicate;
  if (s.stamp_s < it->second.last_stamp_s) return SampleVerdict::kRejectedOutOfOrder;
  return SampleVerdict::kFused;
}

void FilterBank::reject(UavId id, SampleVerdict v) {
  total_.add(v);
  per_id_[id].add(v);
}

SampleVerdict FilterBank::ingest(const TelemetrySample& s) {
  SampleVerdict v = classify(s);
  if (v == SampleVerdict::kInitialized) {
    Entry e{KalmanFilter(settings_.model), s.stamp_s, s.accel_mps2};
    e.filter.initialize(s.position_m, s.velocity_mps);
    entries_.emplace(s.id, std::move(e));
  } else if (v == SampleVerdict::kFused && s.stamp_s - entries_.at(s.id).last_stamp_s > settings_.max_gap_s) {
    Entry& e = entries_.at(s.id);
    v = SampleVerdict::kReinitialized;
    e.filter.initialize(s.position_m, s.velocity_mps);
    e.last_stamp_s = s.stamp_s;
    e.last_accel_mps2 = s.accel_mps2;
    e.gated_in_a_row = 0;
  } else if (v == SampleVerdict::kFused) {
    Entry& e = entries_.at(s.id);
    // Predicted once, on a copy: the gate looks at it, the update refines it.
    // The control of step k-1 is the acceleration measured with sample k-1 (eq. 3).
    KalmanFilter next = e.filter;
    next.predict(s.stamp_s - e.last_stamp_s, e.last_accel_mps2);
    State z;
    z << s.position_m, s.velocity_mps;
    if (settings_.innovation_gate_nis > 0.0 && next.innovation_nis(z) > settings_.innovation_gate_nis) {
      const bool stale = settings_.stale_after_s > 0.0 && s.stamp_s - e.last_stamp_s > settings_.stale_after_s;
      v = stale ? SampleVerdict::kReacquired
                : (++e.gated_in_a_row > settings_.innovation_reset_after ? SampleVerdict::kReinitialized
                                                                          : SampleVerdict::kRejectedInnovation);
    }
    if (v == SampleVerdict::kFused) {
      next.update(s.position_m, s.velocity_mps);
      e.filter = next;
    } else if (v == SampleVerdict::kReinitialized || v == SampleVerdict::kReacquired) {
      e.filter.initialize(s.position_m, s.velocity_mps);
    }
    if (v != SampleVerdict::kRejectedInnovation) {
      e.last_stamp_s = s.stamp_s;
      e.last_accel_mps2 = s.accel_mps2;
      e.gated_in_a_row = 0;
    }
  }
  total_.add(v);
  per_id_[s.id].add(v);
  return v;
}

const KalmanFilter* FilterBank::filter(UavId id) const {
  const auto it = entries_.find(id);
  return it == entries_.end() ? nullptr : &it->second.filter;
}

std::optional<double> FilterBank::last_stamp_s(UavId id) const {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  return it->second.last_stamp_s;
}

std::optional<Estimate> FilterBank::estimate_at(UavId id, double t_s) const {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  const double dt = t_s - it->second.last_stamp_s;
  if (dt <= 0.0) return it->second.filter.estimate();
  return propagate(it->second.filter.estimate(), settings_.model, 1, dt);
}

SampleCounters FilterBank::counters(UavId id) const {
  const auto it = per_id_.find(id);
  return it == per_id_.end() ? SampleCounters{} : it->second;
}

std::set<UavId> FilterBank::ids() const {
  std::set<UavId> out;
  for (const auto& [id, e] : entries_) out.insert(id);
  return out;
}

}  // namespace uavrelay::estimation
