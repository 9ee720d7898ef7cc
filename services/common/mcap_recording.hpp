#pragma once
// A mission's DDS samples into an MCAP file (libs/mcap) as rosbag2 and Foxglove read
// it: profile ros2, one channel per topic under its ROS 2 name (rt/tracker1/telemetry
// -> /tracker1/telemetry), message encoding cdr (the sample re-serialized by its Fast
// DDS type: the same bytes ROS 2 puts on the wire, encapsulation header included),
// schema encoding ros2idl generated from idl/ (uavrelay/msgs/ros2idl_schemas.hpp), log
// and publish time = mission time (t_s) in nanoseconds. Chunks are closed every
// `flush_every_steps` steps, so a killed recorder loses at most those steps of the
// recording (the trace CSV loses at most its last line).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/msgs/ros2idl_schemas.hpp"

namespace uavrelay::services {

class McapRecording {
 public:
  explicit McapRecording(const std::string& path, long flush_every_steps = 10)
      : path_(path), file_(path, std::ios::binary | std::ios::trunc), flush_every_(flush_every_steps) {
    if (!file_) throw std::runtime_error("cannot write " + path);
    mcap::WriterOptions o;
    o.library = "uavrelay-recorder";
    writer_ = std::make_unique<mcap::Writer>(file_, o);
  }

  [[nodiscard]] const std::string& path() const { return path_; }

  /// rt/<name> -> /<name> (ROS 2 hides the DDS prefix).
  static std::string ros_topic(const std::string& dds_topic) {
    return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(2) : "/" + dds_topic;
  }
  /// uavrelay_msgs::msg::dds_::RelayState_ -> uavrelay_msgs/msg/RelayState.
  static std::string ros_type(std::string dds_type) {
    const auto dds = dds_type.find("dds_::");
    if (dds != std::string::npos) dds_type.erase(dds, 6);
    if (!dds_type.empty() && dds_type.back() == '_') dds_type.pop_back();
    for (std::size_t i; (i = dds_type.find("::")) != std::string::npos;) dds_type.replace(i, 2, "/");
    return dds_type;
  }

  template <class PubSub>
  void record(const std::string& dds_topic, const typename PubSub::type& sample, double t_s) {
    PubSub type;
    auto* data = const_cast<typename PubSub::type*>(&sample);  // Fast DDS's serialize takes void*
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
    if (!type.serialize(data, &payload)) throw std::runtime_error("CDR serialization failed on " + dds_topic);
    const auto t_ns = t_s > 0.0 ? static_cast<std::uint64_t>(std::llround(t_s * 1e9)) : 0;
    writer_->write(channel(dds_topic, type.getName()), t_ns, t_ns, {payload.data, payload.length});
  }

  /// After each recorded step: closes a chunk every flush_every_steps steps.
  void step_done(std::int64_t step) {
    if (flush_every_ > 0 && (step + 1) % flush_every_ == 0) writer_->flush_chunk();
  }
  /// Summary and footer. The recorder calls it on every way out it controls.
  void close() {
    if (closed_) return;
    closed_ = true;
    writer_->close();
    file_.close();
  }
  [[nodiscard]] std::uint64_t messages() const { return writer_->message_count(); }

 private:
  std::uint16_t channel(const std::string& dds_topic, const std::string& dds_type) {
    if (const auto it = channels_.find(dds_topic); it != channels_.end()) return it->second;
    const std::string type = ros_type(dds_type);
    auto s = schemas_.find(type);
    if (s == schemas_.end()) {
      const std::string_view text = msgs::ros2idl_schema(type);
      if (text.empty()) throw std::logic_error("no ros2idl schema generated for " + type);
      s = schemas_.emplace(type, writer_->add_schema(type, "ros2idl", std::string(text))).first;
    }
    // rosbag2 reads the offered QoS of each channel; empty = its defaults.
    const auto id = writer_->add_channel(s->second, ros_topic(dds_topic), "cdr", {{"offered_qos_profiles", ""}});
    channels_.emplace(dds_topic, id);
    return id;
  }

  std::string path_;
  std::ofstream file_;
  long flush_every_;
  std::unique_ptr<mcap::Writer> writer_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
  bool closed_ = false;
};

}  // namespace uavrelay::services
