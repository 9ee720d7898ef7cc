#pragma once
// PX4 autopilot samples <-> the mission's frames and clock, without any DDS: the
// services convert the uXRCE-DDS messages (idl/px4_msgs, PX4 v1.15.4's definitions) to
// and from these structs. Two conversions matter:
//  - frames: each vehicle's local NED frame has its own origin (where its EKF2
//    started, published as ref_lat/ref_lon/ref_alt); the mission's shared ENU frame is
//    the tangent plane at one mission geodetic origin. A position goes NED -> lat/lon
//    (the vehicle's projection) -> ENU (the mission's projection); see geodetic.hpp.
//  - time: PX4 stamps are microseconds on the autopilot's clock (since boot, or the
//    companion's clock when uXRCE-DDS time sync is on); BootClock maps them to mission
//    time from the arrival times of the samples.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "uavrelay/autopilot/geodetic.hpp"

namespace uavrelay::autopilot {

/// One vehicle's local NED frame (reference `vehicle_ref`) against the mission's ENU
/// frame (tangent plane at `mission_origin`, up = altitude above the origin's).
class FrameMap {
 public:
  FrameMap(Geodetic mission_origin, Geodetic vehicle_ref);
  [[nodiscard]] Eigen::Vector3d enu_from_ned_m(const Eigen::Vector3d& ned_m) const;
  [[nodiscard]] Eigen::Vector3d ned_from_enu_m(const Eigen::Vector3d& enu_m) const;
  /// Velocities and accelerations at position `ned_m`: the derivative of the position
  /// map, by central difference over +-1 s of motion (the maps are smooth at that scale:
  /// the error is below 1e-9 relative). This includes the rotation between the two
  /// tangent planes (meridian convergence, about the longitude difference times
  /// sin(latitude): 0.9 degrees for 100 km east at 45 degrees).
  [[nodiscard]] Eigen::Vector3d enu_from_ned_rate(const Eigen::Vector3d& ned_m, const Eigen::Vector3d& ned_rate) const;
  [[nodiscard]] Eigen::Vector3d ned_from_enu_rate(const Eigen::Vector3d& enu_m, const Eigen::Vector3d& enu_rate) const;

 private:
  LocalProjection mission_;
  LocalProjection vehicle_;
};

/// ENU yaw (0 = east, counter-clockwise) <-> PX4's NED yaw (0 = north, clockwise),
/// both wrapped to [-pi, pi).
double ned_yaw_from_enu(double enu_yaw_rad);
double enu_yaw_from_ned(double ned_yaw_rad);

struct BootClockSettings {
  std::size_t window = 64;    ///< samples the offset estimate looks back over
  double reboot_jump_s = 1.0; ///< a stamp this much older than the last one = the autopilot rebooted
};

/// Autopilot stamps (us) -> mission time (s). The offset mission - autopilot is the
/// smallest (arrival - stamp) of the last `window` samples: transport delay only ever
/// adds, so the minimum is the tightest bound, and a window follows slow drift of the
/// autopilot's crystal. A stamp far older than the previous one starts afresh (reboot).
class BootClock {
 public:
  explicit BootClock(BootClockSettings settings = {});
  /// A sample stamped `stamp_us` arrived at mission time `arrival_s`; returns its mission time.
  double on_sample(std::uint64_t stamp_us, double arrival_s);
  [[nodiscard]] bool anchored() const { return !window_.empty(); }
  /// Mission time of an autopilot stamp (anchored() required).
  [[nodiscard]] double mission_s(std::uint64_t stamp_us) const;
  /// Autopilot stamp of a mission time (for setpoints), clamped at 0 (anchored() required).
  [[nodiscard]] std::uint64_t autopilot_us(double mission_s) const;
  [[nodiscard]] int reboots() const { return reboots_; }

 private:
  [[nodiscard]] double offset_s() const;
  BootClockSettings settings_;
  std::deque<double> window_;  ///< arrival - stamp of the last samples
  std::uint64_t last_stamp_us_ = 0;
  int reboots_ = 0;
};

/// The fields of PX4's vehicle_local_position (msg/VehicleLocalPosition.msg) a tracker
/// or relay uses. NED, metres, m/s, m/s^2; stamps in us on the autopilot clock.
struct LocalPosition {
  std::uint64_t timestamp_us = 0;
  std::uint64_t timestamp_sample_us = 0;  ///< when the estimate is valid (0: use timestamp_us)
  bool xy_valid = false, z_valid = false, v_xy_valid = false, v_z_valid = false;
  float x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, ax = 0, ay = 0, az = 0;
  float heading = 0;  ///< NED yaw, rad
  bool xy_global = false, z_global = false;
  double ref_lat = 0, ref_lon = 0;
  float ref_alt = 0;
};

/// A position fix in the mission frame.
struct Fix {
  double t_s = 0.0;  ///< time of the estimate, on the clock the arrival times were given on
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< ENU
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;  ///< ENU yaw
  Geodetic vehicle_ref;      ///< the vehicle's NED origin (ref_lat, ref_lon, ref_alt): its setpoints' frame
};

/// A horizontal kinematic state (the relay model's, eq. 13-16) from a fix.
struct PlanarState {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< ENU
  double heading_rad = 0.0;  ///< ENU yaw
  double speed_mps = 0.0;    ///< horizontal
};
/// The state `dt_s` after the fix (the fix's horizontal position carried on at its
/// velocity; dt_s on the fix's clock, may be 0): speed = horizontal speed; heading =
/// course over ground when the speed is at least `min_course_speed_mps` (the model's
/// heading is the direction of travel), else the autopilot's heading (a hovering
/// airframe's course is noise).
PlanarState planar_state(const Fix& fix, double dt_s, double min_course_speed_mps = 1.0);

/// The fix of a sample, or why there is none (naming the PX4 field): horizontal
/// position or velocity not valid, no global reference (the frame cannot be placed on
/// the globe), a non-finite value. Missing vertical validity keeps the fix, with the
/// mission altitude `fallback_up_m` as up and 0 vertical velocity. `arrival_s` is when
/// the sample arrived, on any clock that runs at the autopilot's rate (the tracker uses
/// this host's wall clock: DDS reception times); the fix's t_s is on that clock.
struct FixResult {
  std::optional<Fix> fix;
  std::string rejected;  ///< empty when fix is set
};
FixResult fix_from_local_position(const LocalPosition& s, const Geodetic& mission_origin, BootClock& clock,
                                  double arrival_s, double fallback_up_m);

/// PX4's trajectory_setpoint (msg/TrajectorySetpoint.msg): NED local frame of the
/// vehicle; NaN = not controlled.
struct TrajectorySetpoint {
  std::uint64_t timestamp_us = 0;
  float position[3] = {0, 0, 0};
  float velocity[3] = {0, 0, 0};
  float acceleration[3] = {0, 0, 0};
  float jerk[3] = {0, 0, 0};
  float yaw = 0;
  float yawspeed = 0;
};

/// The setpoint that flies the relay toward `target_enu_m` (the plan's next waypoint)
/// at `speed_mps` with ENU heading `heading_rad`, in the relay vehicle's NED frame:
/// position and velocity controlled, acceleration, jerk and yaw rate left to PX4 (NaN).
TrajectorySetpoint setpoint_to(const Eigen::Vector3d& target_enu_m, double heading_rad, double speed_mps,
                               const FrameMap& relay_frame, std::uint64_t stamp_us);

/// The PX4 message set this build speaks (idl/px4_msgs; checked against upstream by
/// scripts/check-px4-msgs): announced in every participant's user data.
inline constexpr const char* kPx4MessageSet = "px4_msgs v1.15.4";

/// True when two CDR payload lengths (bytes, with the 4-byte encapsulation header) can be
/// the same fixed-size message: equal once padded to 4 bytes (RTPS allows a writer to pad
/// the serialized payload to a multiple of 4). Another PX4 version's vehicle_local_position,
/// with a field added or removed, differs (its fields would be read at wrong offsets).
[[nodiscard]] constexpr bool same_cdr_length(std::uint32_t a_bytes, std::uint32_t b_bytes) {
  return (a_bytes + 3u) / 4u == (b_bytes + 3u) / 4u;
}

/// What a service says of samples of another message set on `topic`: "PX4 sends <topic>
/// samples of 212 bytes where px4_msgs v1.15.4's are 204: the autopilot flies another
/// PX4 version's messages ...".
[[nodiscard]] std::string foreign_message_set(const std::string& topic, std::uint32_t got_bytes, std::uint32_t expected_bytes);

}  // namespace uavrelay::autopilot
