#include "uavrelay/viewing/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "uavrelay/geometry/link_probability.hpp"

namespace uavrelay::viewing {
namespace {

using nlohmann::json;

json stamp(double t_s) {
  const double sec = std::floor(std::max(0.0, t_s));
  auto nsec = static_cast<long long>(std::llround((std::max(0.0, t_s) - sec) * 1e9));
  auto s = static_cast<long long>(sec);
  if (nsec >= 1000000000LL) ++s, nsec -= 1000000000LL;
  return {{"sec", s}, {"nsec", nsec}};
}
// Positions to 1 cm (the trace prints mm; a viewer needs neither, and 17 digits per
// coordinate triple the file).
double cm(double x) { return std::round(x * 100.0) / 100.0; }
json vec3(double x, double y, double z) { return {{"x", cm(x)}, {"y", cm(y)}, {"z", cm(z)}}; }
double q(double x) { return std::round(x * 1000.0) / 1000.0; }
json color(const Rgba& c) { return {{"r", q(c.r)}, {"g", q(c.g)}, {"b", q(c.b)}, {"a", q(c.a)}}; }
json pose(double x, double y, double yaw_rad = 0.0) {
  return {{"position", vec3(x, y, 0.0)},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw_rad / 2)}, {"w", std::cos(yaw_rad / 2)}}}};
}
json entity(const std::string& id, double t_s) {
  return {{"timestamp", stamp(t_s)}, {"frame_id", "mission"}, {"id", id},   {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false},   {"metadata", json::array()},          {"arrows", json::array()},
          {"cubes", json::array()},  {"spheres", json::array()},           {"cylinders", json::array()},
          {"lines", json::array()},  {"triangles", json::array()},         {"texts", json::array()},
          {"models", json::array()}};
}
json sphere(const Vec2& c, double diameter_m, const Rgba& col) {
  return {{"pose", pose(c.x(), c.y())}, {"size", vec3(diameter_m, diameter_m, diameter_m)}, {"color", color(col)}};
}
json text(const Vec2& at, const std::string& s, const Rgba& col) {
  return {{"pose", pose(at.x(), at.y())}, {"billboard", true}, {"font_size", 14.0}, {"scale_invariant", true},
          {"color", color(col)}, {"text", s}};
}
json line(int type, std::vector<Vec2> points, double thickness_px, const Rgba& col, const std::vector<Rgba>& colors = {}) {
  json pts = json::array();
  for (const auto& p : points) pts.push_back(vec3(p.x(), p.y(), 0.0));
  json cols = json::array();
  for (const auto& c : colors) cols.push_back(color(c));
  return {{"type", type},           {"pose", pose(0.0, 0.0)}, {"thickness", thickness_px}, {"scale_invariant", true},
          {"points", pts},          {"color", color(col)},    {"colors", cols},            {"indices", json::array()}};
}
constexpr int kLineStrip = 0, kLineLoop = 1, kLineList = 2;
// Trails (the live view, a replay): one LINE_STRIP per UAV, its id in the metadata in order.
json trails_entity(double t_s, const std::vector<Trail>& trails) {
  json e = entity("trails", t_s);
  for (const auto& t : trails) {
    e["lines"].push_back(line(kLineStrip, t.points_m, 2.0, t.relay ? Rgba{0.95, 0.55, 0.1, 0.8} : Rgba{0.2, 0.5, 1.0, 0.8}));
    e["metadata"].push_back({{"key", "trail" + std::to_string(e["lines"].size() - 1)}, {"value", t.id}});
  }
  return e;
}
std::vector<Vec2> circle(const Vec2& c, double r, int n = 48) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    p.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return p;
}
Vec2 where(const TrackerView& t) { return t.estimate_m ? *t.estimate_m : t.truth_m; }
double radius(const TrackerView& t) { return t.estimate_m ? t.radius_m : 0.0; }

}  // namespace

Rgba probability_color(double p, double alpha) {
  p = std::clamp(p, 0.0, 1.0);
  return {std::min(1.0, 2.0 * (1.0 - p)), std::min(1.0, 2.0 * p), 0.1, alpha};
}

std::vector<Link> links(const StepView& v) {
  std::vector<Link> out;
  const std::size_t n = v.trackers.size();
  // The live relays as (node index, position): relay 1 is node 0, relay k node N + k - 1.
  std::vector<std::pair<std::size_t, Vec2>> relays;
  if (v.relay_alive) relays.emplace_back(0, v.relay_m);
  for (std::size_t r = 0; r < v.more_relays.size(); ++r) {
    if (v.more_relays[r].alive) relays.emplace_back(n + 1 + r, v.more_relays[r].position_m);
  }
  for (const auto& [node, at] : relays) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& t = v.trackers[i];
      out.push_back({std::min(node, i + 1), std::max(node, i + 1),
                     geometry::relay_link_probability(v.range_m, radius(t), (where(t) - at).norm())});
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto &a = v.trackers[i], &b = v.trackers[j];
      out.push_back({i + 1, j + 1, geometry::tracker_link_probability(v.range_m, where(a), radius(a), where(b), radius(b))});
    }
  }
  for (std::size_t a = 0; a < relays.size(); ++a) {
    for (std::size_t b = a + 1; b < relays.size(); ++b) {
      out.push_back({relays[a].first, relays[b].first,
                     geometry::relay_link_probability(v.range_m, 0.0, (relays[a].second - relays[b].second).norm())});
    }
  }
  return out;
}

std::string scene_update_json(const StepView& v) {
  const double size_m = std::max(50.0, v.range_m / 60.0);  // markers visible at the scale of R
  json entities = json::array();
  // A relay: a cube along its heading, its range circle; grey, unlabelled "(dead)" and
  // without a circle once its software died (several relays: the airframe loiters).
  const auto relay_entity = [&](const std::string& id, const std::string& label, const Vec2& at, double heading_rad, bool alive) {
    json e = entity(id, v.t_s);
    e["cubes"].push_back({{"pose", pose(at.x(), at.y(), heading_rad)},
                          {"size", vec3(2.0 * size_m, size_m, size_m)},
                          {"color", color(alive ? Rgba{0.95, 0.55, 0.1, 1.0} : Rgba{0.5, 0.5, 0.5, 1.0})}});
    e["texts"].push_back(text(at, alive ? label : label + " (dead)", {1, 1, 1, 1}));
    if (alive) e["lines"].push_back(line(kLineLoop, circle(at, v.range_m), 1.5, {0.95, 0.55, 0.1, 0.6}));
    if (!v.more_relays.empty()) e["metadata"].push_back({{"key", "alive"}, {"value", alive ? "true" : "false"}});
    return e;
  };
  // Relay 1 is entity "relay" (labelled relay1 among several) and carries the step's score.
  json relay = relay_entity("relay", v.more_relays.empty() ? "relay" : "relay1", v.relay_m, v.relay_heading_rad, v.relay_alive);
  relay["metadata"].push_back({{"key", "step"}, {"value", std::to_string(v.step)}});
  relay["metadata"].push_back({{"key", "graph_connected"}, {"value", v.graph_connected ? "true" : "false"}});
  relay["metadata"].push_back({{"key", "star_connected"}, {"value", v.star_connected ? "true" : "false"}});
  relay["metadata"].push_back({{"key", "graph_feasible"}, {"value", v.graph_feasible ? "true" : "false"}});
  entities.push_back(relay);
  for (const auto& r : v.more_relays) entities.push_back(relay_entity(r.name, r.name, r.position_m, r.heading_rad, r.alive));
  for (const auto& t : v.trackers) {
    const std::string name = "tracker" + std::to_string(t.id);
    json e = entity(name, v.t_s);
    // An outage shows: a tracker the relay did not hear this step (out of reach, or the
    // simulated radio cut it) is drawn pale and labelled so.
    e["spheres"].push_back(sphere(t.truth_m, size_m, t.heard ? Rgba{0.2, 0.5, 1.0, 1.0} : Rgba{0.55, 0.6, 0.7, 0.6}));
    if (t.estimate_m) {
      e["spheres"].push_back(sphere(*t.estimate_m, std::max(size_m, 2.0 * t.radius_m), {0.7, 0.7, 0.7, 0.35}));
    }
    e["texts"].push_back(text(t.truth_m, t.heard ? name : name + " (not heard)", {1, 1, 1, 1}));
    e["lines"].push_back(line(kLineLoop, circle(t.truth_m, v.range_m), 1.0, {0.2, 0.5, 1.0, 0.25}));
    e["metadata"].push_back({{"key", "heard"}, {"value", t.heard ? "true" : "false"}});
    if (!t.truth_known) e["metadata"].push_back({{"key", "truth"}, {"value", "missing"}});
    entities.push_back(e);
  }
  // Links: one LINE_LIST, a colour per vertex (both ends of a link the same).
  std::vector<Vec2> pts;
  std::vector<Rgba> cols;
  json link_entity = entity("links", v.t_s);
  const std::size_t n = v.trackers.size();
  const auto at = [&](std::size_t k) {
    return k == 0 ? v.relay_m : (k <= n ? v.trackers[k - 1].truth_m : v.more_relays[k - n - 1].position_m);
  };
  const auto name_of = [&](std::size_t k) {
    return k == 0 ? std::string("relay") : (k <= n ? "tracker" + std::to_string(v.trackers[k - 1].id) : v.more_relays[k - n - 1].name);
  };
  for (const auto& l : links(v)) {
    pts.push_back(at(l.a));
    pts.push_back(at(l.b));
    cols.push_back(probability_color(l.probability));
    cols.push_back(probability_color(l.probability));
    const std::string a = name_of(l.a), b = name_of(l.b);
    char p[32];
    std::snprintf(p, sizeof p, "%.4f", l.probability);
    link_entity["metadata"].push_back({{"key", "p_" + a + "_" + b}, {"value", p}});
  }
  link_entity["lines"].push_back(line(kLineList, pts, 3.0, {1, 1, 1, 1}, cols));
  entities.push_back(link_entity);
  if (!v.trails.empty()) entities.push_back(trails_entity(v.t_s, v.trails));
  // Plans (the live view): each relay's path over its horizon, a sphere per waypoint.
  if (!v.plans.empty()) {
    json plan = entity("plan", v.t_s);
    for (const auto& p : v.plans) {
      plan["lines"].push_back(line(kLineStrip, p.points_m, 1.5, {1.0, 0.85, 0.6, 0.9}));
      plan["metadata"].push_back({{"key", "plan" + std::to_string(plan["lines"].size() - 1)}, {"value", p.id}});
      for (std::size_t i = 1; i < p.points_m.size(); ++i) plan["spheres"].push_back(sphere(p.points_m[i], size_m / 2, {1.0, 0.85, 0.6, 0.9}));
    }
    entities.push_back(plan);
  }
  return json{{"deletions", json::array()}, {"entities", entities}}.dump();
}

void TrailKeeper::push(const std::string& id, bool relay, const Vec2& at) {
  auto it = std::find_if(trails_.begin(), trails_.end(), [&](const Trail& t) { return t.id == id; });
  if (it == trails_.end()) it = trails_.insert(trails_.end(), Trail{id, {}, relay});
  auto& p = it->points_m;
  p.push_back(at);
  if (last_ > 0 && p.size() > last_) p.erase(p.begin(), p.end() - static_cast<std::ptrdiff_t>(last_));
  if (p.size() > max_) {  // thin the older half: every other point
    std::vector<Vec2> thinned;
    const std::size_t half = p.size() / 2;
    for (std::size_t i = 0; i < half; i += 2) thinned.push_back(p[i]);
    thinned.insert(thinned.end(), p.begin() + static_cast<std::ptrdiff_t>(half), p.end());
    p = std::move(thinned);
  }
}

void TrailKeeper::pass(const StepView& v) {
  push("relay", true, v.relay_m);
  for (const auto& r : v.more_relays) push(r.name, true, r.position_m);
  for (const auto& t : v.trackers) push("tracker" + std::to_string(t.id), false, t.truth_m);
}

void TrailKeeper::add(StepView& v) {
  pass(v);
  v.trails = trails_;
}

std::string with_trails(const std::string& scene_json, const StepView& v) {
  json scene = json::parse(scene_json);
  auto& entities = scene.at("entities");
  for (auto it = entities.begin(); it != entities.end();) it = it->value("id", "") == "trails" ? entities.erase(it) : it + 1;
  if (!v.trails.empty()) entities.push_back(trails_entity(v.t_s, v.trails));
  return scene.dump();
}

std::optional<StepView> scene_positions(const std::string& scene_json, std::string& why) {
  const json scene = json::parse(scene_json, nullptr, false);
  if (scene.is_discarded() || !scene.contains("entities") || !scene["entities"].is_array()) {
    why = "not a SceneUpdate (no entities)";
    return std::nullopt;
  }
  const auto position = [](const json& shape) { return Vec2(shape["pose"]["position"]["x"].get<double>(), shape["pose"]["position"]["y"].get<double>()); };
  const auto meta = [](const json& e, const std::string& key) -> std::optional<std::string> {
    for (const auto& kv : e.value("metadata", json::array())) {
      if (kv.value("key", "") == key) return kv.value("value", "");
    }
    return std::nullopt;
  };
  StepView v;
  bool relay = false;
  try {
    for (const auto& e : scene["entities"]) {
      const std::string id = e.value("id", "");
      if (id == "relay" && !e["cubes"].empty()) {
        relay = true;
        v.relay_m = position(e["cubes"][0]);
        const auto step = meta(e, "step");
        if (!step) {
          why = "the relay entity has no step";
          return std::nullopt;
        }
        v.step = std::stoll(*step);
        v.graph_connected = meta(e, "graph_connected") == "true";
        v.star_connected = meta(e, "star_connected") == "true";
        v.graph_feasible = meta(e, "graph_feasible") == "true";
        v.relay_alive = meta(e, "alive") != "false";
        v.t_s = e["timestamp"]["sec"].get<double>() + e["timestamp"]["nsec"].get<double>() * 1e-9;
      } else if (id.rfind("relay", 0) == 0 && !e["cubes"].empty()) {
        v.more_relays.push_back({id, position(e["cubes"][0]), 0.0, meta(e, "alive") != "false"});
      } else if (id.rfind("tracker", 0) == 0 && !e["spheres"].empty()) {
        TrackerView t;
        t.id = static_cast<std::uint32_t>(std::stoul(id.substr(7)));
        t.truth_m = position(e["spheres"][0]);
        t.heard = meta(e, "heard") == "true";
        t.truth_known = meta(e, "truth") != "missing";
        v.trackers.push_back(t);
      }
    }
  } catch (const std::exception& e) {  // a field of another type, a bad number
    why = std::string("a malformed entity: ") + e.what();
    return std::nullopt;
  }
  if (!relay) {
    why = "no relay entity";
    return std::nullopt;
  }
  return v;
}

void Timeline::add(const StepView& v) {
  if (v.step < 0) return;
  const auto k = static_cast<std::size_t>(v.step);
  if (k >= codes_.size()) codes_.resize(k + 1, '.');
  codes_[k] = v.graph_connected ? '2' : v.graph_feasible ? '1' : '0';
}

std::string Timeline::json() const { return nlohmann::json{{"steps", codes_.size()}, {"codes", codes_}}.dump(); }

const std::string& timeline_jsonschema() {
  static const std::string s =
      R"({"title":"uavrelay.Timeline","type":"object","properties":{"steps":{"type":"integer","minimum":0},)"
      R"("codes":{"type":"string","description":"one character per step from 0: 2 connected, 1 feasible, 0 infeasible, . not drawn"}}})";
  return s;
}

std::string location_fix_json(double t_s, const std::string& frame_id, const autopilot::LocalProjection& origin,
                              const Vec2& enu_m, double up_m) {
  const Eigen::Vector2d ll = origin.lat_lon_deg(enu_m.y(), enu_m.x());
  json cov = json::array();
  for (int i = 0; i < 9; ++i) cov.push_back(0.0);
  return json{{"timestamp", stamp(t_s)},
              {"frame_id", frame_id},
              {"latitude", ll.x()},
              {"longitude", ll.y()},
              {"altitude", origin.reference().alt_m + up_m},
              {"position_covariance", cov},
              {"position_covariance_type", 0}}
      .dump();
}

namespace {
// This project's JSON Schemas of what it writes (not Foxglove's files): enough for a
// reader to know the fields, with Foxglove's type names as titles.
const char* kTime = R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";
const char* kVec3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
const char* kColor = R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
std::string pose_schema() {
  return std::string(R"({"type":"object","properties":{"position":)") + kVec3 +
         R"(,"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";
}
std::string array_of(const std::string& item) { return R"({"type":"array","items":)" + item + "}"; }
std::string object(const std::string& title, const std::vector<std::pair<std::string, std::string>>& props) {
  std::string s = R"({"title":")" + title + R"(","type":"object","properties":{)";
  for (std::size_t i = 0; i < props.size(); ++i) {
    if (i > 0) s.push_back(',');
    s.push_back('"');
    s.append(props[i].first);
    s.append("\":");
    s.append(props[i].second);
  }
  s.append("}}");
  return s;
}
}  // namespace

const std::string& scene_update_jsonschema() {
  static const std::string s = [] {
    const std::string num = R"({"type":"number"})", boolean = R"({"type":"boolean"})", str = R"({"type":"string"})";
    const std::string solid = object("foxglove.SpherePrimitive", {{"pose", pose_schema()}, {"size", kVec3}, {"color", kColor}});
    const std::string cube = object("foxglove.CubePrimitive", {{"pose", pose_schema()}, {"size", kVec3}, {"color", kColor}});
    const std::string line = object("foxglove.LinePrimitive", {{"type", R"({"type":"integer","enum":[0,1,2]})"},
                                                               {"pose", pose_schema()},
                                                               {"thickness", num},
                                                               {"scale_invariant", boolean},
                                                               {"points", array_of(kVec3)},
                                                               {"color", kColor},
                                                               {"colors", array_of(kColor)},
                                                               {"indices", array_of(R"({"type":"integer","minimum":0})")}});
    const std::string text = object("foxglove.TextPrimitive", {{"pose", pose_schema()},
                                                               {"billboard", boolean},
                                                               {"font_size", num},
                                                               {"scale_invariant", boolean},
                                                               {"color", kColor},
                                                               {"text", str}});
    const std::string kv = object("foxglove.KeyValuePair", {{"key", str}, {"value", str}});
    const std::string unused = R"({"type":"array"})";  // arrows, cylinders, triangles, models: written empty
    const std::string ent = object("foxglove.SceneEntity", {{"timestamp", kTime},
                                                            {"frame_id", str},
                                                            {"id", str},
                                                            {"lifetime", kTime},
                                                            {"frame_locked", boolean},
                                                            {"metadata", array_of(kv)},
                                                            {"arrows", unused},
                                                            {"cubes", array_of(cube)},
                                                            {"spheres", array_of(solid)},
                                                            {"cylinders", unused},
                                                            {"lines", array_of(line)},
                                                            {"triangles", unused},
                                                            {"texts", array_of(text)},
                                                            {"models", unused}});
    const std::string del = object("foxglove.SceneEntityDeletion", {{"timestamp", kTime}, {"type", R"({"type":"integer"})"}, {"id", str}});
    return object("foxglove.SceneUpdate", {{"deletions", array_of(del)}, {"entities", array_of(ent)}});
  }();
  return s;
}

const std::string& location_fix_jsonschema() {
  static const std::string s = object("foxglove.LocationFix", {{"timestamp", kTime},
                                                               {"frame_id", R"({"type":"string"})"},
                                                               {"latitude", R"({"type":"number"})"},
                                                               {"longitude", R"({"type":"number"})"},
                                                               {"altitude", R"({"type":"number"})"},
                                                               {"position_covariance", R"({"type":"array","items":{"type":"number"},"minItems":9,"maxItems":9})"},
                                                               {"position_covariance_type", R"({"type":"integer","enum":[0,1,2,3]})"}});
  return s;
}

}  // namespace uavrelay::viewing
