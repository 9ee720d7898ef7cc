#pragma once
// A tracker whose telemetry comes from its PX4 autopilot over uXRCE-DDS:
// rt/[<px4_namespace>/]fmu/out/vehicle_local_position (PX4 v1.15.4's message,
// idl/px4_msgs). Each sample is placed in the mission's ENU frame through the mission's
// geodetic origin (autopilot::fix_from_local_position) and on this host's wall clock
// from its reception time (autopilot::BootClock); at each step the newest fix is put on
// the mission clock through the last tick (mission time = tick time + wall time since
// the tick x time scale). A step gets telemetry only when a fix newer than the one sent
// before, and at most `max_age_wall_s` old, exists; otherwise none (the relay predicts).
// The truth topic carries the same newest fix while it is that fresh: on an airframe
// the autopilot's estimate is the best the recorder can know of where the tracker is. Samples the autopilot
// marks invalid are counted by reason and logged with the PX4 field.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"
#include "sensor_source.hpp"
#include "uavrelay/autopilot/px4.hpp"
#include "uavrelay/transport/participant.hpp"
#include "uavrelay/transport/topics.hpp"

namespace uavrelay::services {

class Px4Sensors final : public SensorSource {
 public:
  Px4Sensors(transport::Participant& p, std::uint32_t id, const std::string& px4_namespace,
             autopilot::Geodetic mission_origin, double time_scale, double max_age_wall_s)
      : topic_(transport::px4_topic(px4_namespace, "out", "vehicle_local_position")),
        reader_(p.reader<px4_msgs::msg::VehicleLocalPositionPubSubType>(topic_, transport::kPx4Qos)),
        id_(id),
        origin_(mission_origin),
        time_scale_(time_scale),
        max_age_wall_s_(max_age_wall_s) {}

  [[nodiscard]] const std::string& topic() const { return topic_; }

  /// The mission clock at a tick: call right after each tick arrives.
  void on_tick(double t_s) {
    tick_t_s_ = t_s;
    tick_wall_s_ = now_wall_s();
  }

  /// Takes every waiting sample; keeps the newest fix. Cheap: call on every wake-up.
  void drain() {
    samples_.clear();
    received_.clear();
    reader_.take(samples_, received_);
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const auto r = autopilot::fix_from_local_position(to_local(samples_[i]), origin_, clock_, received_[i], up_m_);
      if (!r.fix) {
        if (rejected_[r.rejected]++ == 0) spdlog::warn("PX4 sample on {} rejected: {}", topic_, r.rejected);
        continue;
      }
      if (!latest_ || r.fix->t_s >= latest_->t_s) latest_ = r.fix;
    }
  }

  std::optional<estimation::TelemetrySample> sample(std::int64_t /*step*/, double t_s) override {
    drain();
    if (!fresh()) {
      ++stale_;
      return std::nullopt;
    }
    if (sent_wall_s_ && latest_->t_s <= *sent_wall_s_) return std::nullopt;  // nothing new since the last step
    sent_wall_s_ = latest_->t_s;
    estimation::TelemetrySample s;
    s.id = id_;
    s.stamp_s = std::min(t_s, tick_t_s_ + (latest_->t_s - *tick_wall_s_) * time_scale_);
    s.position_m = latest_->position_m;
    s.velocity_mps = latest_->velocity_mps;
    s.accel_mps2 = latest_->accel_mps2;
    return s;
  }

  /// The newest fix while fresh: an autopilot silent for longer leaves the row without
  /// a position (marked incomplete) rather than with an old one.
  std::optional<mobility::TrackerState> truth(std::int64_t /*step*/) const override {
    if (!fresh()) return std::nullopt;
    mobility::TrackerState t;
    t.position_m = latest_->position_m.head<2>();
    t.velocity_mps = latest_->velocity_mps.head<2>();
    t.accel_mps2 = latest_->accel_mps2.head<2>();
    return t;
  }

  /// Mission altitude for fixes without a vertical estimate.
  void set_fallback_up_m(double up_m) { up_m_ = up_m; }
  /// Rejected samples by reason, steps whose newest fix was too old, autopilot reboots.
  [[nodiscard]] const std::map<std::string, long>& rejected() const { return rejected_; }
  [[nodiscard]] long stale_steps() const { return stale_; }
  [[nodiscard]] int reboots() const { return clock_.reboots(); }

 private:
  /// A fix at most max_age_wall_s older than the last tick.
  [[nodiscard]] bool fresh() const {
    return latest_ && tick_wall_s_ && *tick_wall_s_ - latest_->t_s <= max_age_wall_s_;
  }
  static double now_wall_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }
  static autopilot::LocalPosition to_local(const px4_msgs::msg::VehicleLocalPosition& m) {
    autopilot::LocalPosition l;
    l.timestamp_us = m.timestamp();
    l.timestamp_sample_us = m.timestamp_sample();
    l.xy_valid = m.xy_valid();
    l.z_valid = m.z_valid();
    l.v_xy_valid = m.v_xy_valid();
    l.v_z_valid = m.v_z_valid();
    l.x = m.x(), l.y = m.y(), l.z = m.z();
    l.vx = m.vx(), l.vy = m.vy(), l.vz = m.vz();
    l.ax = m.ax(), l.ay = m.ay(), l.az = m.az();
    l.heading = m.heading();
    l.xy_global = m.xy_global();
    l.z_global = m.z_global();
    l.ref_lat = m.ref_lat();
    l.ref_lon = m.ref_lon();
    l.ref_alt = m.ref_alt();
    return l;
  }

  std::string topic_;
  transport::Reader<px4_msgs::msg::VehicleLocalPositionPubSubType> reader_;
  std::uint32_t id_;
  autopilot::Geodetic origin_;
  double time_scale_;
  double max_age_wall_s_;
  double up_m_ = 0.0;
  autopilot::BootClock clock_;
  std::optional<autopilot::Fix> latest_;  ///< t_s on this host's wall clock
  std::optional<double> sent_wall_s_;
  double tick_t_s_ = 0.0;
  std::optional<double> tick_wall_s_;
  std::map<std::string, long> rejected_;
  long stale_ = 0;
  std::vector<px4_msgs::msg::VehicleLocalPosition> samples_;
  std::vector<double> received_;
};

}  // namespace uavrelay::services
