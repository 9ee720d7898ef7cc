#pragma once
// A DDS sample's CDR bytes as they travel (encapsulation header included): what ROS 2
// tools, rosbag2 and Foxglove decode. Serialized again by the sample's Fast DDS type.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace uavrelay::services {

template <class PubSub>
std::string to_cdr(const typename PubSub::type& sample) {
  PubSub type;
  auto* data = const_cast<typename PubSub::type*>(&sample);  // Fast DDS's serialize takes void*
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error(std::string("CDR serialization failed for ") + type.getName());
  return {reinterpret_cast<const char*>(payload.data), payload.length};
}

/// The inverse: a sample from its CDR bytes (a recording's), or std::runtime_error.
template <class PubSub>
typename PubSub::type from_cdr(const std::string& bytes) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(payload.data));
  payload.length = static_cast<std::uint32_t>(bytes.size());
  typename PubSub::type out;
  if (!type.deserialize(&payload, &out)) throw std::runtime_error(std::string("CDR deserialization failed for ") + type.getName());
  return out;
}

/// uavrelay_msgs::msg::dds_::RelayState_ -> uavrelay_msgs/msg/RelayState.
inline std::string ros_type(std::string dds_type) {
  const auto dds = dds_type.find("dds_::");
  if (dds != std::string::npos) dds_type.erase(dds, 6);
  if (!dds_type.empty() && dds_type.back() == '_') dds_type.pop_back();
  for (std::size_t i; (i = dds_type.find("::")) != std::string::npos;) dds_type.replace(i, 2, "/");
  return dds_type;
}
/// rt/<name> -> /<name> (ROS 2 hides the DDS prefix).
inline std::string ros_topic(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(2) : "/" + dds_topic;
}

}  // namespace uavrelay::services
