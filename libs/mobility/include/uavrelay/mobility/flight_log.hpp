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
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

#include "uavrelay/mobility/scenario.hpp"

namespace uavrelay::mobility {

/// A bad flight log: the message starts with "file:line:column:" (line and column
/// 1-based; column = field number) where a position in the file is known.
class FlightLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Plausibility and size limits of a log (the callers pass config::limits); the
/// defaults accept anything.
struct FlightLogLimits {
  double max_speed_mps = std::numeric_limits<double>::infinity();  ///< logged velocity, and distance / time between samples
  std::string max_speed_note;  ///< appended to a speed refusal (where the limit comes from, how to raise it)
  std::size_t max_trackers = std::numeric_limits<std::size_t>::max();
  std::size_t max_steps = std::numeric_limits<std::size_t>::max();  ///< of the resampled grid
  std::size_t max_samples = std::numeric_limits<std::size_t>::max();  ///< rows of the log
  std::size_t max_states = std::numeric_limits<std::size_t>::max();  ///< grid steps x trackers
};

/// Loads and resamples a flight log. Throws FlightLogError for an unreadable file, a
/// missing column, a bad or non-finite number, a tracker with fewer than two samples,
/// non-increasing time within a tracker, trackers with no common time span, or a log
/// past `limits` (a speed, the number of trackers or samples, the steps or states of
/// the grid), checked before the grid is allocated.
[[nodiscard]] Trajectory load_flight_log(const std::string& path, double step_s = 2.0, const FlightLogLimits& limits = {});

/// The same for a log held in memory; `name` stands for the file in messages (the
/// flight-log fuzz target feeds it arbitrary bytes).
[[nodiscard]] Trajectory parse_flight_log(std::string_view text, const std::string& name, double step_s = 2.0,
                                          const FlightLogLimits& limits = {});

}  // namespace uavrelay::mobility
