#pragma once
// The tracker's Fast DDS wiring: mission::TrackerLoop's ports over its telemetry and
// truth writers.
#include "../common/service.hpp"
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


}  // namespace uavrelay::services
