#pragma once
// The tracker's Fast DDS wiring: mission::TrackerLoop's ports over its telemetry and
// truth writers.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <memory>
#include <signal.h>
#include <unistd.h>

#include "../common/follower.hpp"
#include "../common/service.hpp"
#include "px4_source.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mission/tracker_loop.hpp"

namespace uavrelay::services {

// The tracker's ports over its two writers.
class DdsTrackerPorts final : public mission::TrackerPorts {
 public:
  DdsTrackerPorts(transport::Participant& p, const Mission& m, std::uint32_t id)
      : id_(id), altitude_m_(m.config.scenario.sensors.altitude_m),
        telemetry(p.writer<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos)),
        truth(p.writer<msg::SimTruthPubSubType>(m.topics.truth(id), transport::kTelemetryQos)) {}
  void publish_telemetry(const estimation::TelemetrySample& s, std::int64_t step) override {
    auto out = to_message(s, step);
    if (!telemetry.write(out)) spdlog::error("telemetry write refused by the middleware (step {})", step);
  }
  void publish_truth(const mission::TruthOut& t) override {
    msg::SimTruth st;
    stamp_step(st, t.t_s, t.step);
    st.uav_id(id_);
    st.position_m({t.state.position_m.x(), t.state.position_m.y(), altitude_m_});
    st.velocity_mps({t.state.velocity_mps.x(), t.state.velocity_mps.y(), 0.0});
    st.accel_mps2({t.state.accel_mps2.x(), t.state.accel_mps2.y(), 0.0});
    if (!truth.write(st)) spdlog::error("truth write refused by the middleware (step {})", t.step);
  }

 private:
  std::uint32_t id_;
  double altitude_m_;

 public:
  transport::Writer<msg::TrackerTelemetryPubSubType> telemetry;
  transport::Writer<msg::SimTruthPubSubType> truth;
};


struct TrackerOptions {
  std::uint32_t id = 1;
  std::int64_t die_at = -1;  ///< testing: SIGKILL itself after this step
  Px4Options px4;
};

inline void add_tracker_options(CLI::App& app, TrackerOptions& o) {
  app.add_option("--id", o.id, "tracker id (as in the scenario)")->required();
  add_px4_options(app, o.px4,
                  "where the telemetry comes from: sim (the scenario's trajectory and sensors) or px4 (the autopilot's "
                  "vehicle_local_position over uXRCE-DDS; needs real time and mission.origin)");
  app.add_option("--crash-after-step", o.die_at, "testing: crash (SIGKILL itself) after this step")->group("");
}

/// Where tracker `id` is in the scenario's roster (--id names one of them).
inline std::size_t tracker_index(const Mission& m, std::uint32_t id) {
  const auto it = std::find(m.trajectory.ids.begin(), m.trajectory.ids.end(), id);
  if (it == m.trajectory.ids.end()) throw CLI::ValidationError("--id", "no tracker " + std::to_string(id) + " in the scenario");
  return static_cast<std::size_t>(it - m.trajectory.ids.begin());
}

/// One tracker process: its participant, sensors (simulated or its PX4's), ports, loop
/// and the follower's skeleton.
class DdsTracker {
 public:
  DdsTracker(const Mission& m, const TrackerOptions& o, std::size_t index)
      : o_(o), p_(join(m, o)),
        sensors_(make_sensors(m, index)), ports_(*p_, m, o.id), loop_(*sensors_, ports_),
        follower(*p_, m, transport::tracker_namespace(o.id), Role::kTracker) {
    // Secure missions: every relay must read the telemetry, the recorder the truth
    // (besides the ticks and reports) before the start, or this process rejoins (one
    // relay matched is not enough: the other would never hear this tracker).
    follower.startup.need(ports_.telemetry, std::max(1, m.run.fleet.relays));
    follower.startup.need(ports_.truth, 1);
    follower.watch_start();
    follower.observers.watch(ports_.telemetry);
    follower.observers.watch(ports_.truth);
  }
  /// Between ticks: the autopilot's samples taken.
  std::size_t idle() {
    if (autopilot_ != nullptr) autopilot_->drain();
    return 0;
  }
  /// One step flown and reported done (then the test-only crash).
  void step(const mission::Tick& tick) {
    if (autopilot_ != nullptr) autopilot_->on_tick(tick.t_s);
    loop_.step(tick.step, tick.t_s);
    if (!follower.observers.wait_acked(tick.step)) return;  // (stopped: the tick source says so next)
    follower.reporter.done(tick.step);
    if (tick.step == o_.die_at) {
      spdlog::warn("crashing after step {} (--crash-after-step)", tick.step);
      kill(getpid(), SIGKILL);
    }
  }
  void after_steps() const {
    if (autopilot_ != nullptr) log_px4_summary(autopilot_->input(), autopilot_->stale_steps());
  }

 private:
  // The PX4 options checked (usage errors), then the mission joined.
  static std::unique_ptr<transport::Participant> join(const Mission& m, const TrackerOptions& o) {
    require_px4_source_for_px4_options(o.px4);
    if (o.px4.px4()) require_px4_mission(m);
    return join_mission(m, transport::tracker_namespace(o.id));
  }
  std::unique_ptr<mission::SensorSource> make_sensors(const Mission& m, std::size_t index) {
    if (!o_.px4.px4()) return std::make_unique<mission::SimulatedSensors>(m.trajectory, index, m.run.sensors, m.run.seed);
    auto a = std::make_unique<Px4Sensors>(*p_, o_.id, o_.px4.px4_namespace, *m.config.origin, m.config.scenario.sensors.altitude_m,
                                          m.config.time_scale, o_.px4.max_age_s);
    spdlog::info("telemetry from PX4: {} (mission origin {:.6f}, {:.6f}, {:.1f} m)", a->topic(), m.config.origin->lat_deg,
                 m.config.origin->lon_deg, m.config.origin->alt_m);
    autopilot_ = a.get();
    return a;
  }

  const TrackerOptions& o_;
  std::unique_ptr<transport::Participant> p_;
  Px4Sensors* autopilot_ = nullptr;
  std::unique_ptr<mission::SensorSource> sensors_;
  DdsTrackerPorts ports_;
  mission::TrackerLoop loop_;

 public:
  Follower follower;
};

}  // namespace uavrelay::services
