#include "uavrelay/sim/sensors.hpp"

namespace uavrelay::sim {

estimation::TelemetrySample sense(const mobility::TrackerState& truth, mobility::UavId id,
                                  double stamp_s, const SensorSettings& settings, Rng& rng) {
  const auto& n = settings.noise;
  estimation::TelemetrySample s;
  s.id = id;
  s.stamp_s = stamp_s;
  const double px = rng.normal(truth.position_m.x(), n.position_sigma_m);
  const double py = rng.normal(truth.position_m.y(), n.position_sigma_m);
  const double pz = rng.normal(settings.altitude_m, n.position_sigma_m);
  const double vx = rng.normal(truth.velocity_mps.x(), n.velocity_sigma_mps);
  const double vy = rng.normal(truth.velocity_mps.y(), n.velocity_sigma_mps);
  const double vz = rng.normal(0.0, n.velocity_sigma_mps);
  const double ax = rng.normal(truth.accel_mps2.x(), n.accel_sigma_mps2);
  const double ay = rng.normal(truth.accel_mps2.y(), n.accel_sigma_mps2);
  const double az = rng.normal(0.0, n.accel_sigma_mps2);
  s.position_m = estimation::Vec3(px, py, pz);
  s.velocity_mps = estimation::Vec3(vx, vy, vz);
  s.accel_mps2 = estimation::Vec3(ax, ay, az);
  return s;
}

}  // namespace uavrelay::sim
