#include "uavrelay/autopilot/px4.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace uavrelay::autopilot {
namespace {
constexpr double kPi = std::numbers::pi;

double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

bool finite(std::initializer_list<float> values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}
}  // namespace

FrameMap::FrameMap(Geodetic mission_origin, Geodetic vehicle_ref) : mission_(mission_origin), vehicle_(vehicle_ref) {}

Eigen::Vector3d FrameMap::enu_from_ned_m(const Eigen::Vector3d& ned_m) const {
  const Eigen::Vector2d ll = vehicle_.lat_lon_deg(ned_m.x(), ned_m.y());
  const Eigen::Vector2d ne = mission_.north_east_m(ll.x(), ll.y());
  const double up = vehicle_.reference().alt_m - ned_m.z() - mission_.reference().alt_m;
  return {ne.y(), ne.x(), up};
}

Eigen::Vector3d FrameMap::ned_from_enu_m(const Eigen::Vector3d& enu_m) const {
  const Eigen::Vector2d ll = mission_.lat_lon_deg(enu_m.y(), enu_m.x());
  const Eigen::Vector2d ne = vehicle_.north_east_m(ll.x(), ll.y());
  const double down = vehicle_.reference().alt_m - (mission_.reference().alt_m + enu_m.z());
  return {ne.x(), ne.y(), down};
}

Eigen::Vector3d FrameMap::enu_from_ned_rate(const Eigen::Vector3d& ned_m, const Eigen::Vector3d& ned_rate) const {
  return (enu_from_ned_m(ned_m + ned_rate) - enu_from_ned_m(ned_m - ned_rate)) / 2.0;
}

Eigen::Vector3d FrameMap::ned_from_enu_rate(const Eigen::Vector3d& enu_m, const Eigen::Vector3d& enu_rate) const {
  return (ned_from_enu_m(enu_m + enu_rate) - ned_from_enu_m(enu_m - enu_rate)) / 2.0;
}

double ned_yaw_from_enu(double enu_yaw_rad) { return wrap_pi(kPi / 2.0 - enu_yaw_rad); }
double enu_yaw_from_ned(double ned_yaw_rad) { return wrap_pi(kPi / 2.0 - ned_yaw_rad); }

BootClock::BootClock(BootClockSettings settings) : settings_(settings) {
  settings_.window = std::max<std::size_t>(1, settings_.window);
}

double BootClock::offset_s() const { return *std::min_element(window_.begin(), window_.end()); }

double BootClock::on_sample(std::uint64_t stamp_us, double arrival_s) {
  const double stamp_s = static_cast<double>(stamp_us) * 1e-6;
  const auto jump_us = static_cast<std::uint64_t>(settings_.reboot_jump_s * 1e6);
  if (!window_.empty() && stamp_us + jump_us < last_stamp_us_) {
    window_.clear();  // the autopilot rebooted: its clock started again
    ++reboots_;
    last_stamp_us_ = stamp_us;
  } else {
    last_stamp_us_ = std::max(last_stamp_us_, stamp_us);
  }
  window_.push_back(arrival_s - stamp_s);
  while (window_.size() > settings_.window) window_.pop_front();
  return mission_s(stamp_us);
}

double BootClock::mission_s(std::uint64_t stamp_us) const { return static_cast<double>(stamp_us) * 1e-6 + offset_s(); }

std::uint64_t BootClock::autopilot_us(double mission_s) const {
  const double us = std::round((mission_s - offset_s()) * 1e6);
  return us <= 0.0 ? 0 : static_cast<std::uint64_t>(us);
}

FixResult fix_from_local_position(const LocalPosition& s, const Geodetic& mission_origin, BootClock& clock,
                                  double arrival_s, double fallback_up_m) {
  if (!s.xy_valid) return {std::nullopt, "xy_valid is false (no horizontal position)"};
  if (!s.v_xy_valid) return {std::nullopt, "v_xy_valid is false (no horizontal velocity)"};
  if (!s.xy_global) return {std::nullopt, "xy_global is false (the local frame has no global reference)"};
  if (!finite({s.x, s.y, s.vx, s.vy, s.ax, s.ay, s.heading}) || !std::isfinite(s.ref_lat) || !std::isfinite(s.ref_lon)) {
    return {std::nullopt, "a position, velocity, acceleration, heading or reference field is not finite"};
  }
  if (std::abs(s.ref_lat) > 90.0 || std::abs(s.ref_lon) > 180.0) {
    return {std::nullopt, fmt::format("ref_lat/ref_lon out of range ({}, {})", s.ref_lat, s.ref_lon)};
  }
  const bool vertical = s.z_valid && s.z_global && s.v_z_valid && finite({s.z, s.vz, s.az, s.ref_alt});
  const Geodetic ref{s.ref_lat, s.ref_lon, vertical ? static_cast<double>(s.ref_alt) : 0.0};
  const FrameMap frame(mission_origin, ref);
  const Eigen::Vector3d ned(s.x, s.y, vertical ? s.z : 0.0);
  const Eigen::Vector3d v_ned(s.vx, s.vy, vertical ? s.vz : 0.0);
  const Eigen::Vector3d a_ned(s.ax, s.ay, vertical ? s.az : 0.0);
  Fix f;
  f.t_s = clock.on_sample(s.timestamp_us, arrival_s);
  if (s.timestamp_sample_us != 0 && s.timestamp_sample_us <= s.timestamp_us) f.t_s = clock.mission_s(s.timestamp_sample_us);
  f.position_m = frame.enu_from_ned_m(ned);
  if (!vertical) f.position_m.z() = fallback_up_m;
  f.velocity_mps = frame.enu_from_ned_rate(ned, v_ned);
  f.accel_mps2 = frame.enu_from_ned_rate(ned, a_ned);
  if (!vertical) f.velocity_mps.z() = f.accel_mps2.z() = 0.0;
  // The heading turns with the tangent planes too: map a unit step along it.
  const Eigen::Vector3d along = frame.enu_from_ned_rate(ned, {std::cos(s.heading), std::sin(s.heading), 0.0});
  f.heading_rad = std::atan2(along.y(), along.x());
  f.vehicle_ref = ref;
  return {f, {}};
}

PlanarState planar_state(const Fix& fix, double dt_s, double min_course_speed_mps) {
  PlanarState p;
  const Eigen::Vector2d v = fix.velocity_mps.head<2>();
  p.position_m = fix.position_m.head<2>() + dt_s * v;
  p.speed_mps = v.norm();
  p.heading_rad = p.speed_mps >= min_course_speed_mps ? std::atan2(v.y(), v.x()) : fix.heading_rad;
  return p;
}

TrajectorySetpoint setpoint_to(const Eigen::Vector3d& target_enu_m, double heading_rad, double speed_mps,
                               const FrameMap& relay_frame, std::uint64_t stamp_us) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d v_enu(speed_mps * std::cos(heading_rad), speed_mps * std::sin(heading_rad), 0.0);
  const Eigen::Vector3d p = relay_frame.ned_from_enu_m(target_enu_m);
  const Eigen::Vector3d v = relay_frame.ned_from_enu_rate(target_enu_m, v_enu);
  const Eigen::Vector3d along = relay_frame.ned_from_enu_rate(target_enu_m, {std::cos(heading_rad), std::sin(heading_rad), 0.0});
  TrajectorySetpoint sp;
  sp.timestamp_us = stamp_us;
  for (int i = 0; i < 3; ++i) {
    sp.position[i] = static_cast<float>(p[i]);
    sp.velocity[i] = static_cast<float>(v[i]);
    sp.acceleration[i] = kNaN;
    sp.jerk[i] = kNaN;
  }
  sp.yaw = static_cast<float>(std::atan2(along.y(), along.x()));
  sp.yawspeed = kNaN;
  return sp;
}

std::string foreign_message_set(const std::string& topic, std::uint32_t got_bytes, std::uint32_t expected_bytes) {
  return fmt::format("PX4 sends {} samples of {} bytes where {}'s are {}: the autopilot flies another PX4 version's "
                     "messages (its fields would be read at the wrong places), so they are refused; fly the PX4 release "
                     "of docs/ros2.md, \"PX4's messages\", or rebuild uavrelay with that release's idl/px4_msgs",
                     topic, got_bytes, kPx4MessageSet, expected_bytes);
}

}  // namespace uavrelay::autopilot
