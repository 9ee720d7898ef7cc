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
#include <optional>
#include <string>

#include "../common/px4.hpp"
#include "uavrelay/mission/tracker_loop.hpp"

namespace uavrelay::services {

class Px4Sensors final : public mission::SensorSource {
 public:
  Px4Sensors(transport::Participant& p, std::uint32_t id, const std::string& px4_namespace,
             autopilot::Geodetic mission_origin, double fallback_up_m, double time_scale, double max_age_wall_s)
      : input_(p, px4_namespace, mission_origin, fallback_up_m),
        id_(id),
        time_scale_(time_scale),
        max_age_wall_s_(max_age_wall_s) {}

  [[nodiscard]] const std::string& topic() const { return input_.topic(); }

  /// The mission clock at a tick: call right after each tick arrives.
  void on_tick(double t_s) {
    tick_t_s_ = t_s;
    tick_wall_s_ = Px4Position::now_wall_s();
  }

  /// Takes every waiting sample; keeps the newest fix. Cheap: call on every wake-up.
  void drain() { input_.drain(); }

  std::optional<estimation::TelemetrySample> sample(std::int64_t /*step*/, double t_s) override {
    drain();
    const auto fix = fresh();
    if (!fix) {
      ++stale_;
      return std::nullopt;
    }
    if (sent_wall_s_ && fix->t_s <= *sent_wall_s_) return std::nullopt;  // nothing new since the last step
    sent_wall_s_ = fix->t_s;
    estimation::TelemetrySample s;
    s.id = id_;
    s.stamp_s = std::min(t_s, tick_t_s_ + (fix->t_s - *tick_wall_s_) * time_scale_);
    s.position_m = fix->position_m;
    s.velocity_mps = fix->velocity_mps;
    s.accel_mps2 = fix->accel_mps2;
    return s;
  }

  /// The newest fix while fresh: an autopilot silent for longer leaves the row without
  /// a position (marked incomplete) rather than with an old one.
  std::optional<mobility::TrackerState> truth(std::int64_t /*step*/) const override {
    const auto fix = fresh();
    if (!fix) return std::nullopt;
    mobility::TrackerState t;
    t.position_m = fix->position_m.head<2>();
    t.velocity_mps = fix->velocity_mps.head<2>();
    t.accel_mps2 = fix->accel_mps2.head<2>();
    return t;
  }

  [[nodiscard]] const Px4Position& input() const { return input_; }
  /// Steps whose newest fix was too old.
  [[nodiscard]] long stale_steps() const { return stale_; }

 private:
  /// A fix at most max_age_wall_s older than the last tick.
  [[nodiscard]] std::optional<autopilot::Fix> fresh() const {
    if (!tick_wall_s_) return std::nullopt;
    return input_.fresh(*tick_wall_s_, max_age_wall_s_);
  }

  Px4Position input_;
  std::uint32_t id_;
  double time_scale_;
  double max_age_wall_s_;
  std::optional<double> sent_wall_s_;
  double tick_t_s_ = 0.0;
  std::optional<double> tick_wall_s_;
  long stale_ = 0;
};

}  // namespace uavrelay::services
