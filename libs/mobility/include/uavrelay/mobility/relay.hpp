#pragma once
// Relay kinematics of the seed paper (eq. 13-16): constant altitude, state
// (position, heading), one control (speed, heading change) per step.
#include <Eigen/Core>
#include <vector>

namespace uavrelay::mobility {

using Vec2 = Eigen::Vector2d;

struct RelayState {
  Vec2 position_m = Vec2::Zero();  ///< ENU plane
  double heading_rad = 0.0;        ///< ENU yaw, 0 = east, counter-clockwise positive
  double speed_mps = 0.0;          ///< speed flown during the last step
};

struct RelayControl {
  double speed_mps = 0.0;  ///< V_D, eq. 16
  double turn_rad = 0.0;   ///< heading change this step, |turn| <= theta_max (eq. 15)
};

/// The discrete control set U of eq. 19: every pair (speed, turn). The paper's
/// default is speeds {20, 30, 40} m/s and turns {-30, 0, +30} deg: 9 controls.
struct ControlSet {
  std::vector<double> speeds_mps{20.0, 30.0, 40.0};
  std::vector<double> turns_rad{-0.5235987755982988, 0.0, 0.5235987755982988};

  /// Controls in a fixed order (turn-major, then speed, both ascending as given),
  /// which is the planners' deterministic tie-break order.
  [[nodiscard]] std::vector<RelayControl> controls() const;
  /// Throws std::invalid_argument when empty or with a non-positive or non-finite value.
  void validate() const;
  [[nodiscard]] double max_speed_mps() const;
  [[nodiscard]] double max_turn_rad() const;
};

/// One step of eq. 13-16: theta <- theta + turn, then p <- p + V ts (cos, sin).
[[nodiscard]] RelayState step_relay(const RelayState& s, const RelayControl& u, double step_s);

/// Wraps an angle to (-pi, pi].
[[nodiscard]] double wrap_angle(double rad);

}  // namespace uavrelay::mobility
