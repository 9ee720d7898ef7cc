#pragma once
// Tracker trajectories from a recorded flight log (CSV).
//
// Format: a header row naming at least t_s, id, x_m, y_m (any order), optionally
// vx_mps and vy_mps; one row per sample; '#' starts a comment line. Each tracker's
// samples must have strictly increasing t_s. The log is resampled by linear
// interpolation onto the grid t0 + k step_s, k = 0.., covering the time span every
// tracker has in common (t0 = latest first sample, the end = earliest last sample).
// Velocities come from the log when given (interpolated), else from the slope of the
// interpolated segment; accelerations from differences of the grid velocities.
#include <stdexcept>
#include <string>

#include "uavrelay/mobility/scenario.hpp"

namespace uavrelay::mobility {

/// A bad flight log: the message starts with "file:line:column:" (line and column
/// 1-based; column = field number) where a position in the file is known.
class FlightLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads and resamples a flight log. Throws FlightLogError for an unreadable file, a
/// missing column, a bad or non-finite number, a tracker with fewer than two samples,
/// non-increasing time within a tracker, or trackers with no common time span.
[[nodiscard]] Trajectory load_flight_log(const std::string& path, double step_s = 2.0);

}  // namespace uavrelay::mobility
