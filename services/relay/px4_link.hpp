#pragma once
// The relay's own autopilot over uXRCE-DDS (PX4 v1.15.4's messages, idl/px4_msgs):
//  - its state: rt/[<ns>/]fmu/out/vehicle_local_position, through the shared PX4 input
//    (services/common/px4.hpp), carried to the tick (autopilot::planar_state);
//  - its setpoints: rt/[<ns>/]fmu/in/offboard_control_mode (position and velocity
//    controlled) and rt/[<ns>/]fmu/in/trajectory_setpoint toward the plan's next state,
//    streamed by a thread of their own at `setpoint_hz` (PX4 leaves offboard when the
//    stream is slower than 2 Hz), the same target repeated between plans. Before the
//    first plan the stream holds the airframe where it is, so the pilot can switch to
//    offboard with a stream already up (PX4 refuses offboard without one).
// Setpoint stamps are on the autopilot's clock as this host sees it: the offset from its
// vehicle_local_position stamps (autopilot::BootClock). uXRCE-DDS shifts incoming stamps
// by the same time-sync offset it adds to outgoing ones, so this holds with and without
// UXRCE_DDS_SYNCT. No setpoint goes out before the first fix: without it there is
// neither a frame (the vehicle's NED origin) nor a clock to stamp with.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "../common/px4.hpp"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "uavrelay/mobility/relay.hpp"

namespace uavrelay::services {

class Px4RelayLink {
 public:
  Px4RelayLink(transport::Participant& p, const std::string& px4_namespace, autopilot::Geodetic mission_origin,
               double altitude_m, double setpoint_hz, double max_age_wall_s)
      : ns_(px4_namespace),
        input_(p, px4_namespace, mission_origin, altitude_m),
        mode_writer_(p.writer<px4_msgs::msg::OffboardControlModePubSubType>(
            transport::px4_topic(px4_namespace, "in", "offboard_control_mode"), transport::kPx4Qos)),
        setpoint_writer_(p.writer<px4_msgs::msg::TrajectorySetpointPubSubType>(
            transport::px4_topic(px4_namespace, "in", "trajectory_setpoint"), transport::kPx4Qos)),
        origin_(mission_origin),
        altitude_m_(altitude_m),
        period_(1.0 / setpoint_hz),
        max_age_wall_s_(max_age_wall_s),
        thread_([this] { run(); }) {}
  ~Px4RelayLink() { stop(); }
  /// Ends the setpoint stream (the mission is over for this relay). Idempotent.
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  Px4RelayLink(const Px4RelayLink&) = delete;
  Px4RelayLink& operator=(const Px4RelayLink&) = delete;

  [[nodiscard]] const std::string& topic() const { return input_.topic(); }

  /// The relay's state at a tick that arrived at `tick_wall_s`: the newest fix at most
  /// max_age old, carried on at its velocity to the tick (x time_scale: mission seconds
  /// per wall second). nullopt (counted) when the autopilot has been silent longer.
  std::optional<mobility::RelayState> state_at(double tick_wall_s, double time_scale) {
    std::lock_guard lock(mutex_);
    input_.drain();
    const auto fix = input_.fresh(tick_wall_s, max_age_wall_s_);
    if (!fix) {
      ++stale_steps_;
      return std::nullopt;
    }
    const auto s = autopilot::planar_state(*fix, (tick_wall_s - fix->t_s) * time_scale);
    return mobility::RelayState{s.position_m, s.heading_rad, s.speed_mps};
  }

  /// Fly toward `next` (the plan's state one step ahead) from now on.
  void fly_to(const mobility::RelayState& next) {
    std::lock_guard lock(mutex_);
    target_ = next;
  }

  /// A position from the autopilot has arrived (the relay reports ready only then, so
  /// step 0 starts where the airframe is).
  [[nodiscard]] bool has_fix() {
    std::lock_guard lock(mutex_);
    input_.drain();
    return input_.latest().has_value();
  }
  [[nodiscard]] long setpoints_sent() const { return sent_.load(); }
  [[nodiscard]] long stale_steps() const {
    std::lock_guard lock(mutex_);
    return stale_steps_;
  }
  void log_summary() const {
    std::lock_guard lock(mutex_);
    log_px4_summary(input_, stale_steps_);
    spdlog::info("PX4: {} setpoints sent to {}", sent_.load(), transport::px4_topic(ns_, "in", "trajectory_setpoint"));
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    auto next = std::chrono::steady_clock::now();
    bool said_waiting = false;
    while (!stop_) {
      input_.drain();
      const auto& fix = input_.latest();
      if (fix) {
        publish(*fix);
      } else if (!said_waiting) {
        said_waiting = true;
        spdlog::info("no fix from {} yet: no setpoints until one arrives", input_.topic());
      }
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period_));
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // late (a loaded machine): the next one now, no burst
      wake_.wait_until(lock, next, [this] { return stop_; });
    }
  }

  // One offboard_control_mode and one trajectory_setpoint, in this order (PX4's
  // examples do the same), stamped now on the autopilot's clock.
  void publish(const autopilot::Fix& fix) {
    const std::uint64_t stamp_us = input_.clock().autopilot_us(Px4Position::now_wall_s());
    px4_msgs::msg::OffboardControlMode mode;
    mode.timestamp(stamp_us);
    mode.position(true);
    mode.velocity(true);
    mode.acceleration(false), mode.attitude(false), mode.body_rate(false), mode.thrust_and_torque(false),
        mode.direct_actuator(false);
    // Before the first plan: hold the fix's position, at no speed.
    const mobility::RelayState hold{fix.position_m.head<2>(), fix.heading_rad, 0.0};
    const mobility::RelayState& t = target_ ? *target_ : hold;
    const auto sp = autopilot::setpoint_to({t.position_m.x(), t.position_m.y(), altitude_m_}, t.heading_rad, t.speed_mps,
                                           autopilot::FrameMap(origin_, fix.vehicle_ref), stamp_us);
    px4_msgs::msg::TrajectorySetpoint m;
    m.timestamp(sp.timestamp_us);
    for (std::size_t i = 0; i < 3; ++i) {
      m.position()[i] = sp.position[i];
      m.velocity()[i] = sp.velocity[i];
      m.acceleration()[i] = sp.acceleration[i];
      m.jerk()[i] = sp.jerk[i];
    }
    m.yaw(sp.yaw);
    m.yawspeed(sp.yawspeed);
    const bool ok = mode_writer_.write(mode) && setpoint_writer_.write(m);
    if (ok) {
      ++sent_;
    } else if (++refused_ == 1) {
      spdlog::error("setpoint write refused by the middleware");
    }
  }

  std::string ns_;
  Px4Position input_;
  transport::Writer<px4_msgs::msg::OffboardControlModePubSubType> mode_writer_;
  transport::Writer<px4_msgs::msg::TrajectorySetpointPubSubType> setpoint_writer_;
  autopilot::Geodetic origin_;
  double altitude_m_;
  double period_;
  double max_age_wall_s_;
  mutable std::mutex mutex_;  ///< everything below, and input_
  std::condition_variable wake_;
  bool stop_ = false;
  std::optional<mobility::RelayState> target_;
  long stale_steps_ = 0;
  long refused_ = 0;
  std::atomic<long> sent_{0};
  std::thread thread_;  ///< last: starts once the rest exists
};

}  // namespace uavrelay::services
