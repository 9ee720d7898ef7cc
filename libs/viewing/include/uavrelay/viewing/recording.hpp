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

/// A trace row as the viewer draws it (estimate radii where the row has them).
[[nodiscard]] StepView step_view(const sim::TraceRow& row, const std::vector<std::uint32_t>& ids, double range_m);

class ViewerWriter {
 public:
  /// `start_utc_ns`: the mission's start, nanoseconds since the Unix epoch (UTC); 0:
  /// not known yet (a recorder before the first tick): set it with start_at before
  /// the first step.
  ViewerWriter(std::ostream& out, std::optional<autopilot::LocalProjection> globe, double up_m, std::string library,
               std::uint64_t start_utc_ns = 0);
  void start_at(std::uint64_t start_utc_ns) { start_ns_ = start_utc_ns; }
  /// Throws std::logic_error while the start is not known (a log time 0 is 1970).
  void step(const StepView& v);
  void flush_chunk() { writer_.flush_chunk(); }
  void close() { writer_.close(); }
  [[nodiscard]] std::uint64_t messages() const { return writer_.message_count(); }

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
