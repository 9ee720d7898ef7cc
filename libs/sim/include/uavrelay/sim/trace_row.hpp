#pragma once
// One trace row from what each relay contributed to a step, for both drivers: the
// in-process runner (sim/run.cpp) and the recorder (uavrelay-recorder, from the
// samples it collected). "The trace equals the in-process run" rests on this one
// function: the lead relay, a dead relay's airframe held at speed 0, and fleet or
// single scoring are decided here only (sim/fleet.hpp for the rules).
#include <limits>
#include <optional>
#include <vector>

#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/sim/run.hpp"

namespace uavrelay::sim {

/// A relay's estimate of one tracker at a step.
struct EstimatePart {
  Vec2 position_m = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  double radius_m = std::numeric_limits<double>::quiet_NaN();  ///< k |v|
  bool heard = false;                                           ///< it fused this step's telemetry
  double sample_age_s = std::numeric_limits<double>::quiet_NaN();
};

/// What one relay contributed to a step.
struct RelayPart {
  std::optional<mobility::RelayState> state;        ///< this step's state; nothing: dead, or it did not come
  std::vector<std::optional<EstimatePart>> estimates;  ///< roster order; nothing: none for this tracker
  /// Roster order: telemetry due at this step that had not reached the relay when it
  /// fused the step (its state's missed_uav_ids; real time: fused late if it comes).
  /// Empty: the row has no late columns (in process, lockstep).
  std::vector<bool> late;
};

/// Builds rows step by step, keeping each relay's last state (a relay without a state
/// at a step is drawn where it was: with several relays it is not alive in the row and
/// its airframe loiters, speed 0; one relay keeps its last state).
class RowAssembler {
 public:
  /// `fleet_rows`: rows of the fleet's form (every relay's state, alive, heard and ages;
  /// fleet scoring): always with several relays, and in process with one relay that
  /// may die (FleetSettings::dies_at_step).
  RowAssembler(std::size_t relays, double range_m, bool fleet_rows)
      : last_(relays), range_m_(range_m), fleet_(fleet_rows || relays > 1) {}

  /// The row of `step`: `truth_m` the trackers' true positions (roster order), `relays`
  /// relay 1 first. Estimates, heard and ages are the first live relay's (one relay:
  /// its own, whatever came); with several relays every relay's heard and ages too.
  /// Late columns (TraceRow::late) when any part has them. Scored by score_fleet over the live relays, or score_step with one.
  [[nodiscard]] TraceRow row(int step, double t_s, std::vector<Vec2> truth_m, const std::vector<RelayPart>& relays);

 private:
  std::vector<std::optional<mobility::RelayState>> last_;
  double range_m_;
  bool fleet_;
};

}  // namespace uavrelay::sim
