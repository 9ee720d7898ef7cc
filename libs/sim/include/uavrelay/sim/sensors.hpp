#pragma once
// Simulated tracker sensors: GNSS position and velocity, IMU acceleration, each with
// independent zero-mean Gaussian noise per axis (the measurement model of eq. 4 and
// eq. 11). Truth comes from mobility (ENU plane at a constant altitude).
#include "uavrelay/core/rng.hpp"
#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/mobility/scenario.hpp"

namespace uavrelay::sim {

struct SensorSettings {
  estimation::NoiseSettings noise;  ///< true sensor noise (1-sigma per axis)
  double altitude_m = 0.0;          ///< constant flight altitude (ENU z)
};

/// The authors' code, converted from per-step units at dt = 2 s (paper-notes §10):
/// true noise sigma_pos 3 m, sigma_vel 0.03 m/step = 0.015 m/s, sigma_acc 0.3 m/step^2
/// = 0.075 m/s^2; their filter assumes ten times more.
inline constexpr estimation::NoiseSettings kAuthorsSensorNoise{0.075, 3.0, 0.015};
inline constexpr estimation::NoiseSettings kAuthorsFilterNoise{0.75, 30.0, 0.15};

/// One noisy telemetry sample of a tracker's true state. Draw order: position x, y,
/// z, velocity x, y, z, acceleration x, y, z.
[[nodiscard]] estimation::TelemetrySample sense(const mobility::TrackerState& truth,
                                                mobility::UavId id, double stamp_s,
                                                const SensorSettings& settings, Rng& rng);

}  // namespace uavrelay::sim
