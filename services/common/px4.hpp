#pragma once
// One PX4 vehicle's position over uXRCE-DDS: rt/[<px4_namespace>/]fmu/out/
// vehicle_local_position (PX4 v1.15.4's message, idl/px4_msgs), each sample placed in
// the mission's ENU frame through the mission's geodetic origin
// (autopilot::fix_from_local_position) and on this host's wall clock from its DDS
// reception time (autopilot::BootClock). The tracker's telemetry source and the
// relay's own-state source read their autopilots through this. Samples the autopilot
// marks invalid are counted by reason; the first of each reason is logged with the PX4
// field. Not thread-safe: one thread drains and reads (the relay locks around it).
#include <atomic>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"
#include "service.hpp"
#include "uavrelay/autopilot/px4.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/transport/participant.hpp"
#include "uavrelay/transport/topics.hpp"

namespace uavrelay::services {

/// The flags of a service that can take its state from a PX4 autopilot.
struct Px4Options {
  std::string source = "sim";  ///< sim | px4
  std::string px4_namespace;   ///< PX4's client namespace (px4_1); empty: rt/fmu/...
  double max_age_s = 0.5;      ///< wall seconds after which a fix is too old for a step
  std::vector<const CLI::Option*> px4_only;  ///< options that mean something with --source px4 only
  [[nodiscard]] bool px4() const { return source == "px4"; }
};
/// --source (described by `source_help`), --px4-namespace, --px4-max-age.
inline void add_px4_options(CLI::App& app, Px4Options& o, const std::string& source_help) {
  app.add_option("--source", o.source, source_help)->check(CLI::IsMember({"sim", "px4"}))->capture_default_str();
  o.px4_only.push_back(
      app.add_option("--px4-namespace", o.px4_namespace, "PX4's topic namespace: px4_1 uses rt/px4_1/fmu/...; empty (default) rt/fmu/..."));
  o.px4_only.push_back(app.add_option("--px4-max-age", o.max_age_s, "wall seconds after which an autopilot fix is too old for a step")
                           ->check(cli::in_range(0.001, 60.0, "s"))
                           ->capture_default_str());
}
/// An option about PX4 given with --source sim is a usage error (it would be ignored).
inline void require_px4_source_for_px4_options(const Px4Options& o) {
  if (o.px4()) return;
  for (const CLI::Option* opt : o.px4_only) {
    if (opt->count() > 0) throw cli::UsageError(opt->get_name() + ": means nothing with --source sim (it is about reading PX4)");
  }
}
/// An autopilot needs the mission on the globe and real time (cli::UsageError, exit 2).
inline void require_px4_mission(const Mission& m) {
  if (!m.config.origin) throw cli::UsageError("--source px4 needs mission.origin (the ENU frame's latitude, longitude, altitude)");
  if (m.lockstep()) throw cli::UsageError("--source px4 flies in real time: set mission.time: realtime (or --time-scale)");
}

/// vehicle_local_position as this build's message set has it (autopilot::kPx4MessageSet),
/// refusing a sample whose serialized length is another's: an autopilot of another PX4
/// version, whose fields would be read at the wrong offsets. Fast DDS matches by topic
/// and type name only, which every PX4 version shares. The refusals are counted here
/// (one PX4 reader per process) for Px4Position to name.
class CheckedLocalPositionType : public px4_msgs::msg::VehicleLocalPositionPubSubType {
 public:
  // Room for another version's longer sample in the reader's history (it preallocates
  // the type's size and drops anything longer before deserialize() could name it).
  CheckedLocalPositionType() { m_typeSize = 4 * expected_length(); }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (!autopilot::same_cdr_length(payload->length, expected_length())) {
      foreign_length().store(payload->length);
      foreign_samples().fetch_add(1);
      return false;
    }
    return VehicleLocalPositionPubSubType::deserialize(payload, data);
  }
  /// This message set's serialized length, encapsulation included (a fixed-size message).
  static std::uint32_t expected_length() {
    static const std::uint32_t n = [] {
      px4_msgs::msg::VehicleLocalPosition m;
      return VehicleLocalPositionPubSubType().getSerializedSizeProvider(&m)();
    }();
    return n;
  }
  static std::atomic<long>& foreign_samples() {
    static std::atomic<long> n{0};
    return n;
  }
  static std::atomic<std::uint32_t>& foreign_length() {
    static std::atomic<std::uint32_t> n{0};
    return n;
  }
};

class Px4Position {
 public:
  Px4Position(transport::Participant& p, const std::string& px4_namespace, autopilot::Geodetic mission_origin,
              double fallback_up_m)
      : topic_(transport::px4_topic(px4_namespace, "out", "vehicle_local_position")),
        reader_(p.reader<CheckedLocalPositionType>(topic_, transport::kPx4Qos)),
        origin_(mission_origin),
        up_m_(fallback_up_m) {}

  [[nodiscard]] const std::string& topic() const { return topic_; }
  [[nodiscard]] transport::Reader<CheckedLocalPositionType>& reader() { return reader_; }

  /// Takes every waiting sample; keeps the newest fix. Cheap: call on every wake-up.
  void drain() {
    samples_.clear();
    received_.clear();
    reader_.take(samples_, received_);
    if (const long foreign = CheckedLocalPositionType::foreign_samples().load(); foreign > foreign_seen_) {
      const std::string why = autopilot::foreign_message_set(topic_, CheckedLocalPositionType::foreign_length().load(),
                                                              CheckedLocalPositionType::expected_length());
      if (foreign_seen_ == 0) spdlog::error("{}", why);
      rejected_["another PX4 message set"] += foreign - foreign_seen_;
      foreign_seen_ = foreign;
    }
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const auto r = autopilot::fix_from_local_position(to_local(samples_[i]), origin_, clock_, received_[i], up_m_);
      if (!r.fix) {
        if (rejected_[r.rejected]++ == 0) spdlog::warn("PX4 sample on {} rejected: {}", topic_, r.rejected);
        continue;
      }
      if (!latest_ || r.fix->t_s >= latest_->t_s) latest_ = r.fix;
    }
  }

  /// The newest fix (t_s on this host's wall clock), if any arrived.
  [[nodiscard]] const std::optional<autopilot::Fix>& latest() const { return latest_; }
  /// The newest fix when it is at most `max_age_s` older than `now_wall_s`.
  [[nodiscard]] std::optional<autopilot::Fix> fresh(double now_wall_s, double max_age_s) const {
    if (latest_ && now_wall_s - latest_->t_s <= max_age_s) return latest_;
    return std::nullopt;
  }
  /// The autopilot's clock, as this host sees it (anchored after the first fix).
  [[nodiscard]] const autopilot::BootClock& clock() const { return clock_; }
  /// Rejected samples by reason, and autopilot reboots.
  [[nodiscard]] const std::map<std::string, long>& rejected() const { return rejected_; }
  [[nodiscard]] long rejected_total() const {
    long n = 0;
    for (const auto& [why, k] : rejected_) n += k;
    return n;
  }
  [[nodiscard]] int reboots() const { return clock_.reboots(); }

  static double now_wall_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }

 private:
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
  transport::Reader<CheckedLocalPositionType> reader_;
  long foreign_seen_ = 0;
  autopilot::Geodetic origin_;
  double up_m_;
  autopilot::BootClock clock_;
  std::optional<autopilot::Fix> latest_;
  std::map<std::string, long> rejected_;
  std::vector<px4_msgs::msg::VehicleLocalPosition> samples_;
  std::vector<double> received_;
};

/// Logs what an autopilot input refused, per reason, and a summary line.
inline void log_px4_summary(const Px4Position& in, long stale_steps) {
  for (const auto& [why, n] : in.rejected()) spdlog::warn("PX4 samples rejected: {} x {}", n, why);
  spdlog::info("PX4 {}: {} samples rejected, {} steps without a fresh fix, {} autopilot reboots", in.topic(),
               in.rejected_total(), stale_steps, in.reboots());
}

}  // namespace uavrelay::services
