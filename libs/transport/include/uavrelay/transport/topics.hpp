#pragma once
// Every topic name and QoS profile name in one place. Names follow the ROS 2 DDS
// conventions (docs/ros2.md): topics rt/<namespace>/<name>, types
// uavrelay_msgs::msg::dds_::<Type>_. The QoS itself lives in configs/dds/uavrelay_qos.xml.
//
// A mission namespace (mission key `namespace`) prefixes every topic, ROS 2's
// multi-robot convention: rt/<ns>/tracker1/telemetry, rt/<ns>/relay/state, ... so
// several missions share a domain on purpose and ROS 2 tools still see them. Without
// one the names are rt/tracker1/telemetry, rt/relay/state, ...
#include <cstdint>
#include <string>

namespace uavrelay::transport {

/// Namespace of tracker `id`: "tracker<id>".
[[nodiscard]] inline std::string tracker_namespace(std::uint32_t id) { return "tracker" + std::to_string(id); }

/// The topic names of one mission.
class Topics {
 public:
  explicit Topics(std::string mission_namespace = "") : ns_(std::move(mission_namespace)) {}
  [[nodiscard]] std::string telemetry(std::uint32_t id) const { return name(tracker_namespace(id) + "/telemetry"); }
  /// Simulation only: the tracker's true state.
  [[nodiscard]] std::string truth(std::uint32_t id) const { return name(tracker_namespace(id) + "/truth"); }
  /// `relay`: the relay's namespace ("relay"; "relay<k>" with several relays).
  [[nodiscard]] std::string relay_state(const std::string& relay = "relay") const { return name(relay + "/state"); }
  [[nodiscard]] std::string relay_plan(const std::string& relay = "relay") const { return name(relay + "/plan"); }
  [[nodiscard]] std::string relay_estimates(const std::string& relay = "relay") const { return name(relay + "/estimates"); }
  [[nodiscard]] std::string clock() const { return name("sim/clock"); }
  [[nodiscard]] std::string step_done() const { return name("sim/step_done"); }
  /// Simulation only: the simulated radio's delivery decisions (uavrelay-radio) for the
  /// relay of namespace `relay`: rt/sim/radio for one relay, rt/sim/radio/relay<k> for
  /// relay k of several.
  [[nodiscard]] std::string radio(const std::string& relay = "relay") const {
    return relay == "relay" ? name("sim/radio") : name("sim/radio/" + relay);
  }
  /// Commands to the whole mission (start, stop, abort) and every process's health.
  [[nodiscard]] std::string command() const { return name("mission/command"); }
  [[nodiscard]] std::string health() const { return name("mission/health"); }
  /// Participant name of a service ("uavrelay/relay", "uavrelay/<ns>/tracker2").
  [[nodiscard]] std::string participant(const std::string& service) const {
    return ns_.empty() ? "uavrelay/" + service : "uavrelay/" + ns_ + "/" + service;
  }
  [[nodiscard]] const std::string& mission_namespace() const { return ns_; }

 private:
  [[nodiscard]] std::string name(const std::string& tail) const { return ns_.empty() ? "rt/" + tail : "rt/" + ns_ + "/" + tail; }
  std::string ns_;
};

/// QoS profiles (<name>_writer / <name>_reader in the XML).
inline constexpr const char* kParticipantProfile = "uavrelay_participant";
inline constexpr const char* kTelemetryQos = "telemetry";    ///< telemetry and truth
inline constexpr const char* kRelayStateQos = "relay_state";
inline constexpr const char* kRelayOutputQos = "relay_output";  ///< plan and estimates
inline constexpr const char* kClockQos = "clock";
inline constexpr const char* kStepDoneQos = "step_done";
/// The radio's decisions: as the relay state (RELIABLE, TRANSIENT_LOCAL, depth 64, a
/// liveliness lease), so none is lost and a dead radio is noticed.
inline constexpr const char* kRadioQos = "relay_state";
inline constexpr const char* kCommandQos = "command";
inline constexpr const char* kHealthQos = "health";
/// PX4's uXRCE-DDS topics (best effort, volatile: they match PX4's writers and readers).
inline constexpr const char* kPx4Qos = "px4";
/// rt/[<px4_namespace>/]fmu/<direction>/<topic>, PX4's naming (namespace px4_<N> for
/// vehicle N of a multi-vehicle setup; empty for a single vehicle).
[[nodiscard]] inline std::string px4_topic(const std::string& px4_namespace, const std::string& direction,
                                           const std::string& topic) {
  return "rt/" + (px4_namespace.empty() ? std::string() : px4_namespace + "/") + "fmu/" + direction + "/" + topic;
}

}  // namespace uavrelay::transport
