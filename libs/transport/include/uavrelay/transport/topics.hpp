#pragma once
// Every topic name and QoS profile name in one place. Names follow the ROS 2 DDS
// conventions (docs/ros2.md): topics rt/<namespace>/<name>, types
// uavrelay_msgs::msg::dds_::<Type>_. The QoS itself lives in configs/dds/uavrelay_qos.xml.
#include <cstdint>
#include <string>

namespace uavrelay::transport {

/// Namespace of tracker `id`: "tracker<id>".
[[nodiscard]] inline std::string tracker_namespace(std::uint32_t id) { return "tracker" + std::to_string(id); }
[[nodiscard]] inline std::string telemetry_topic(std::uint32_t id) { return "rt/" + tracker_namespace(id) + "/telemetry"; }
/// Simulation only: the tracker's true state.
[[nodiscard]] inline std::string truth_topic(std::uint32_t id) { return "rt/" + tracker_namespace(id) + "/truth"; }
inline constexpr const char* kRelayStateTopic = "rt/relay/state";
inline constexpr const char* kRelayPlanTopic = "rt/relay/plan";
inline constexpr const char* kRelayEstimatesTopic = "rt/relay/estimates";
inline constexpr const char* kClockTopic = "rt/sim/clock";
inline constexpr const char* kStepDoneTopic = "rt/sim/step_done";

/// QoS profiles (<name>_writer / <name>_reader in the XML).
inline constexpr const char* kParticipantProfile = "uavrelay_participant";
inline constexpr const char* kTelemetryQos = "telemetry";    ///< telemetry and truth
inline constexpr const char* kRelayStateQos = "relay_state";
inline constexpr const char* kRelayOutputQos = "relay_output";  ///< plan and estimates
inline constexpr const char* kClockQos = "clock";
inline constexpr const char* kStepDoneQos = "step_done";

}  // namespace uavrelay::transport
