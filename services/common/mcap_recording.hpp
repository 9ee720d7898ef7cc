#pragma once
// A mission's DDS samples into an MCAP file (libs/mcap) as rosbag2 and Foxglove read
// it: profile ros2, one channel per topic under its ROS 2 name (rt/tracker1/telemetry
// -> /tracker1/telemetry), message encoding cdr (the sample re-serialized by its Fast
// DDS type: the same bytes ROS 2 puts on the wire, encapsulation header included),
// schema encoding ros2idl generated from idl/ (uavrelay/msgs/ros2idl_schemas.hpp), log
// and publish time = the mission's start (ClockTick.start_utc_ns, UTC) plus mission
// time (t_s), in nanoseconds; the messages' own stamps stay mission time. Chunks are closed every
// `flush_every_steps` steps, so a killed recorder loses at most those steps of the
// recording (the trace CSV loses at most its last line).
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <optional>

#include "cdr.hpp"
#include "service.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/msgs/ros2idl_schemas.hpp"
#include "uavrelay/viewing/recording.hpp"

namespace uavrelay::services {

/// A recording's size on disk and its chunks' before compression.
struct RecordingBytes {
  std::string path;
  double bytes = 0, uncompressed_chunk_bytes = 0;
};

/// What the replay needs to know of the mission (both recordings carry it).
inline viewing::MissionInfo mission_info(const Mission& m) {
  viewing::MissionInfo i;
  i.roster = m.trajectory.ids;
  i.relays = static_cast<std::size_t>(m.run.fleet.relays);
  i.range_m = m.config.range_m;
  i.step_s = m.trajectory.step_s;
  i.steps = static_cast<std::int64_t>(m.trajectory.steps());
  i.uncertainty_k_s = m.run.relay.uncertainty_k_s;
  i.mission_namespace = m.topics.mission_namespace();
  i.scenario = m.config.scenario_id;
  i.algorithm = std::string(sim::to_string(m.config.algorithm));
  i.horizon = m.config.horizon;
  i.origin = m.config.origin;
  i.up_m = m.config.scenario.sensors.altitude_m;
  return i;
}

/// A recording file: its stream and its writer W (mcap::Writer, viewing::ViewerWriter,
/// made by `make` on the stream), a chunk closed every `flush_every_steps` steps, close()
/// once.
template <class W>
class RecordingFile {
 public:
  template <class Make>
  RecordingFile(const std::string& path, long flush_every_steps, Make&& make)
      : path_(path), file_(path, std::ios::binary | std::ios::trunc), flush_every_(flush_every_steps) {
    if (!file_) throw std::runtime_error("cannot write " + path);
    writer_ = make(file_);
  }
  [[nodiscard]] const std::string& path() const { return path_; }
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
  [[nodiscard]] RecordingBytes sizes() const {
    const mcap::Writer& w = raw(*writer_);
    return {path_, static_cast<double>(w.bytes_written()), static_cast<double>(w.uncompressed_chunk_bytes())};
  }

 protected:
  W& writer() { return *writer_; }

 private:
  static const mcap::Writer& raw(const mcap::Writer& w) { return w; }
  static const mcap::Writer& raw(const viewing::ViewerWriter& w) { return w.mcap(); }
  std::string path_;
  std::ofstream file_;
  long flush_every_;
  std::unique_ptr<W> writer_;
  bool closed_ = false;
};

class McapRecording : public RecordingFile<mcap::Writer> {
 public:
  McapRecording(const std::string& path, mcap::Compression compression, const viewing::MissionInfo& info, long flush_every_steps = 10)
      : RecordingFile(path, flush_every_steps, [&](std::ostream& out) {
          mcap::WriterOptions o;
          o.library = "uavrelay-recorder";  // profile ros2
          o.compression = compression;
          auto w = std::make_unique<mcap::Writer>(out, o);
          w->add_metadata(viewing::kMissionMetadata, viewing::to_metadata(info));
          return w;
        }) {}

  template <class PubSub>
  void record(const std::string& dds_topic, const typename PubSub::type& sample, double t_s) {
    const std::uint16_t ch = channel(dds_topic, PubSub().getName());
    std::string cdr = to_cdr<PubSub>(sample);
    if (start_ns_ == 0) {  // (a sample can overtake the first tick: kept until the start is known)
      early_.push_back({ch, t_s, std::move(cdr)});
      return;
    }
    put(ch, t_s, cdr);
  }
  /// The mission's start (UTC nanoseconds, not 0): dates every message, those recorded
  /// before it was known included.
  void start_at(std::uint64_t start_utc_ns) {
    start_ns_ = start_utc_ns;
    for (const auto& e : early_) put(e.channel, e.t_s, e.cdr);
    early_.clear();
  }
  [[nodiscard]] bool dated() const { return start_ns_ != 0; }

 private:
  struct Early {
    std::uint16_t channel;
    double t_s;
    std::string cdr;
  };
  void put(std::uint16_t ch, double t_s, const std::string& cdr) {
    const std::uint64_t t = mcap::log_time_ns(start_ns_, t_s);
    writer().write(ch, t, t, {reinterpret_cast<const std::uint8_t*>(cdr.data()), cdr.size()});
  }
  std::uint16_t channel(const std::string& dds_topic, const std::string& dds_type) {
    if (const auto it = channels_.find(dds_topic); it != channels_.end()) return it->second;
    const std::string type = ros_type(dds_type);
    auto s = schemas_.find(type);
    if (s == schemas_.end()) {
      const std::string_view text = msgs::ros2idl_schema(type);
      if (text.empty()) throw std::logic_error("no ros2idl schema generated for " + type);
      s = schemas_.emplace(type, writer().add_schema(type, "ros2idl", std::string(text))).first;
    }
    // rosbag2 reads the offered QoS of each channel; empty = its defaults.
    const auto id = writer().add_channel(s->second, ros_topic(dds_topic), "cdr", {{"offered_qos_profiles", ""}});
    channels_.emplace(dds_topic, id);
    return id;
  }

  std::map<std::string, std::uint16_t> schemas_, channels_;
  std::uint64_t start_ns_ = 0;
  std::vector<Early> early_;
};

/// The viewer's MCAP file (libs/viewing/recording.hpp) beside the ROS 2 recording.
class ViewerRecording : public RecordingFile<viewing::ViewerWriter> {
 public:
  ViewerRecording(const std::string& path, std::optional<autopilot::LocalProjection> globe, double up_m, mcap::Compression compression,
                  const viewing::MissionInfo& info, long flush_every_steps = 10)
      : RecordingFile(path, flush_every_steps, [&](std::ostream& out) {
          return std::make_unique<viewing::ViewerWriter>(out, std::move(globe), up_m, "uavrelay-recorder", 0, compression, info);
        }) {}
  void step(const viewing::StepView& v) { writer().step(v); }
  void start_at(std::uint64_t start_utc_ns) { writer().start_at(start_utc_ns); }
};

}  // namespace uavrelay::services
