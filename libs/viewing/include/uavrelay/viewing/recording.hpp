#pragma once
// What viewers draw, per step, as an MCAP file of its own (profile none, JSON messages
// with Foxglove's type names, scene.hpp): /viewer/scene (foxglove.SceneUpdate) and,
// with a mission geodetic origin, /<uav>/fix (foxglove.LocationFix) for the relay and
// each tracker; log time = the mission's start (UTC) plus mission time. A file of its own, beside the ROS 2 recording:
// rosbag2 plays only CDR channels whose types it has installed, so that recording stays
// playable as it is, and Foxglove opens both files together.
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/sim/run.hpp"
#include "uavrelay/viewing/scene.hpp"

namespace uavrelay::viewing {

/// What a replay needs to know of the recorded mission: both recordings carry it as the
/// MCAP Metadata record "uavrelay.mission" (strings: numbers as %.17g, the roster as
/// "1,2,3", the origin as "LAT,LON,ALT" or empty).
inline constexpr const char* kMissionMetadata = "uavrelay.mission";
struct MissionInfo {
  std::vector<std::uint32_t> roster;
  std::size_t relays = 1;
  double range_m = 100000.0;
  double step_s = 1.0;
  std::int64_t steps = 0;
  double uncertainty_k_s = 10.0;  ///< the relays' k (estimate radii k |v|)
  std::string mission_namespace;  ///< topics /<ns>/...; empty: none
  std::string scenario, algorithm;
  int horizon = 0;
  std::optional<autopilot::Geodetic> origin;  ///< mission.origin (location fixes)
  double up_m = 0.0;                          ///< the UAVs' altitude above it
};
[[nodiscard]] std::map<std::string, std::string> to_metadata(const MissionInfo& info);
/// The inverse; std::invalid_argument naming the key that is missing or malformed.
[[nodiscard]] MissionInfo mission_info(const std::map<std::string, std::string>& metadata);

/// A trace row as the viewer draws it (estimate radii where the row has them).
[[nodiscard]] StepView step_view(const sim::TraceRow& row, const std::vector<std::uint32_t>& ids, double range_m);

class ViewerWriter {
 public:
  /// `start_utc_ns`: the mission's start, nanoseconds since the Unix epoch (UTC); 0:
  /// not known yet (a recorder before the first tick): set it with start_at before
  /// the first step.
  /// `info`, when given, is written as the "uavrelay.mission" metadata (a replay reads it).
  ViewerWriter(std::ostream& out, std::optional<autopilot::LocalProjection> globe, double up_m, std::string library,
               std::uint64_t start_utc_ns = 0, mcap::Compression compression = mcap::Compression::kNone,
               const std::optional<MissionInfo>& info = std::nullopt);
  void start_at(std::uint64_t start_utc_ns) { start_ns_ = start_utc_ns; }
  /// Throws std::logic_error while the start is not known (a log time 0 is 1970).
  void step(const StepView& v);
  void flush_chunk() { writer_.flush_chunk(); }
  void close() { writer_.close(); }
  [[nodiscard]] std::uint64_t messages() const { return writer_.message_count(); }
  [[nodiscard]] const mcap::Writer& mcap() const { return writer_; }

 private:
  void put(std::uint16_t channel, double t_s, const std::string& json);
  std::uint16_t fix_channel(const std::string& uav);
  mcap::Writer writer_;
  std::optional<autopilot::LocalProjection> globe_;
  double up_m_;
  std::uint64_t start_ns_;
  std::uint16_t scene_ = 0, fix_schema_ = 0;
  std::map<std::string, std::uint16_t> fixes_;
};

}  // namespace uavrelay::viewing
