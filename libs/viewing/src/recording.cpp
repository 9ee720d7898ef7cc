#include "uavrelay/viewing/recording.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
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
mcap::WriterOptions options(std::string library, mcap::Compression compression) {
  mcap::WriterOptions o;
  o.profile = "";
  o.library = std::move(library);
  o.compression = compression;
  return o;
}
std::string number(double x) { return fmt::format("{:.17g}", x); }
double parse_number(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end()) throw std::invalid_argument("no " + key);
  try {
    std::size_t used = 0;
    const double x = std::stod(it->second, &used);
    if (used == it->second.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(key + " is not a number: \"" + it->second + "\"");
}
std::string text_of(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::string() : it->second;
}
}  // namespace

std::map<std::string, std::string> to_metadata(const MissionInfo& info) {
  std::string roster;
  for (auto id : info.roster) {
    if (!roster.empty()) roster += ',';
    roster += std::to_string(id);
  }
  std::map<std::string, std::string> m{{"roster", roster},
                                       {"relays", std::to_string(info.relays)},
                                       {"range_m", number(info.range_m)},
                                       {"step_s", number(info.step_s)},
                                       {"steps", std::to_string(info.steps)},
                                       {"uncertainty_k_s", number(info.uncertainty_k_s)},
                                       {"namespace", info.mission_namespace},
                                       {"scenario", info.scenario},
                                       {"algorithm", info.algorithm},
                                       {"horizon", std::to_string(info.horizon)},
                                       {"up_m", number(info.up_m)},
                                       {"origin", ""}};
  if (info.origin) m["origin"] = number(info.origin->lat_deg) + "," + number(info.origin->lon_deg) + "," + number(info.origin->alt_m);
  return m;
}

MissionInfo mission_info(const std::map<std::string, std::string>& m) {
  MissionInfo info;
  const std::string roster = text_of(m, "roster");
  if (roster.empty()) throw std::invalid_argument("no roster");
  for (std::size_t at = 0; at <= roster.size();) {
    const std::size_t comma = std::min(roster.find(',', at), roster.size());
    const std::string id = roster.substr(at, comma - at);
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos || id.size() > 9) {
      throw std::invalid_argument("roster is not a list of tracker ids: \"" + roster + "\"");
    }
    info.roster.push_back(static_cast<std::uint32_t>(std::stoul(id)));
    at = comma + 1;
  }
  const double relays = parse_number(m, "relays"), steps = parse_number(m, "steps"), horizon = parse_number(m, "horizon");
  if (relays < 1 || relays > 64 || relays != std::floor(relays)) throw std::invalid_argument("relays is not a count of relays");
  if (steps < 0 || steps != std::floor(steps)) throw std::invalid_argument("steps is not a count of steps");
  info.relays = static_cast<std::size_t>(relays);
  info.steps = static_cast<std::int64_t>(steps);
  info.horizon = static_cast<int>(horizon);
  info.range_m = parse_number(m, "range_m");
  info.step_s = parse_number(m, "step_s");
  if (info.range_m <= 0 || info.step_s <= 0) throw std::invalid_argument("range_m and step_s must be positive");
  info.uncertainty_k_s = parse_number(m, "uncertainty_k_s");
  info.up_m = parse_number(m, "up_m");
  info.mission_namespace = text_of(m, "namespace");
  info.scenario = text_of(m, "scenario");
  info.algorithm = text_of(m, "algorithm");
  if (const std::string o = text_of(m, "origin"); !o.empty()) {
    double lat = 0, lon = 0, alt = 0;
    char extra = 0;
    if (std::sscanf(o.c_str(), "%lf,%lf,%lf%c", &lat, &lon, &alt, &extra) != 3) throw std::invalid_argument("origin is not LAT,LON,ALT: \"" + o + "\"");
    info.origin = autopilot::Geodetic{lat, lon, alt};
  }
  return info;
}

ViewerWriter::ViewerWriter(std::ostream& out, std::optional<autopilot::LocalProjection> globe, double up_m, std::string library,
                           std::uint64_t start_utc_ns, mcap::Compression compression, const std::optional<MissionInfo>& info)
    : writer_(out, options(std::move(library), compression)), globe_(std::move(globe)), up_m_(up_m), start_ns_(start_utc_ns) {
  if (info) writer_.add_metadata(kMissionMetadata, to_metadata(*info));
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
