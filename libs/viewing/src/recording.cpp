#include "uavrelay/viewing/recording.hpp"

#include <cmath>
#include <stdexcept>

#include "uavrelay/sim/fleet.hpp"

namespace uavrelay::viewing {

StepView step_view(const sim::TraceRow& row, const std::vector<std::uint32_t>& ids, double range_m) {
  StepView v;
  v.step = row.step;
  v.t_s = row.t_s;
  v.range_m = range_m;
  v.relay_m = row.relay.position_m;
  v.relay_heading_rad = row.relay.heading_rad;
  if (row.relays.size() > 1) {  // several relays: relay 1 is row.relay, the others after it
    v.relay_alive = !row.relay_alive.empty() && row.relay_alive[0];
    for (std::size_t k = 1; k < row.relays.size(); ++k) {
      v.more_relays.push_back({sim::relay_namespace(static_cast<int>(k + 1), static_cast<int>(row.relays.size())), row.relays[k].position_m, row.relays[k].heading_rad,
                               k < row.relay_alive.size() && row.relay_alive[k]});
    }
  }
  v.graph_connected = row.score.graph_connected;
  v.star_connected = row.score.star_connected;
  v.graph_feasible = row.score.graph_feasible;
  for (std::size_t i = 0; i < ids.size() && i < row.truth_m.size(); ++i) {
    TrackerView t;
    t.id = ids[i];
    t.truth_m = row.truth_m[i];
    if (i < row.estimate_m.size() && row.estimate_m[i].allFinite()) {
      t.estimate_m = row.estimate_m[i];
      if (i < row.estimate_radius_m.size() && std::isfinite(row.estimate_radius_m[i])) t.radius_m = row.estimate_radius_m[i];
    }
    t.heard = i < row.heard.size() && row.heard[i];
    v.trackers.push_back(t);
  }
  return v;
}

namespace {
mcap::WriterOptions options(std::string library) {
  mcap::WriterOptions o;
  o.profile = "";
  o.library = std::move(library);
  return o;
}
}  // namespace

ViewerWriter::ViewerWriter(std::ostream& out, std::optional<autopilot::LocalProjection> globe, double up_m, std::string library,
                           std::uint64_t start_utc_ns)
    : writer_(out, options(std::move(library))), globe_(std::move(globe)), up_m_(up_m), start_ns_(start_utc_ns) {
  const auto scene = writer_.add_schema("foxglove.SceneUpdate", "jsonschema", scene_update_jsonschema());
  scene_ = writer_.add_channel(scene, "/viewer/scene", "json");
  if (globe_) fix_schema_ = writer_.add_schema("foxglove.LocationFix", "jsonschema", location_fix_jsonschema());
}

void ViewerWriter::step(const StepView& v) {
  if (start_ns_ == 0) throw std::logic_error("ViewerWriter: the mission's start time is not set");
  put(scene_, v.t_s, scene_update_json(v));
  if (!globe_) return;
  put(fix_channel("relay"), v.t_s, location_fix_json(v.t_s, "relay", *globe_, v.relay_m, up_m_));
  for (const auto& r : v.more_relays) put(fix_channel(r.name), v.t_s, location_fix_json(v.t_s, r.name, *globe_, r.position_m, up_m_));
  for (const auto& t : v.trackers) {
    const std::string name = "tracker" + std::to_string(t.id);
    put(fix_channel(name), v.t_s, location_fix_json(v.t_s, name, *globe_, t.truth_m, up_m_));
  }
}

void ViewerWriter::put(std::uint16_t channel, double t_s, const std::string& json) {
  const auto t_ns = mcap::log_time_ns(start_ns_, t_s);
  writer_.write(channel, t_ns, t_ns, {reinterpret_cast<const std::uint8_t*>(json.data()), json.size()});
}

std::uint16_t ViewerWriter::fix_channel(const std::string& uav) {
  if (const auto it = fixes_.find(uav); it != fixes_.end()) return it->second;
  return fixes_.emplace(uav, writer_.add_channel(fix_schema_, "/" + uav + "/fix", "json")).first->second;
}

}  // namespace uavrelay::viewing
