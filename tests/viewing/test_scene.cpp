// The viewer's messages: links and their probabilities against closed forms, the
// JSON's structure and values, location fixes against the projection's closed form
// along a meridian. (tests/viewing/verify-mcap.mjs checks the same messages against
// Foxglove's own JSON Schemas with ajv.)
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>

#include "uavrelay/viewing/recording.hpp"
#include "uavrelay/viewing/scene.hpp"

#include <sstream>

using namespace uavrelay;
using nlohmann::json;

namespace {
viewing::StepView three() {
  viewing::StepView v;
  v.step = 7;
  v.t_s = 14.25;
  v.range_m = 1000.0;
  v.relay_m = {0.0, 0.0};
  v.relay_heading_rad = 0.5;
  v.trackers = {{1, {900.0, 0.0}, viewing::Vec2(900.0, 0.0), 0.0, true},
                {2, {0.0, 1500.0}, std::nullopt, 0.0, false},
                {3, {-400.0, 0.0}, viewing::Vec2(-400.0, 0.0), 500.0, true}};
  return v;
}
}  // namespace

TEST_CASE("viewer links: every pair once, probabilities of the paper's model", "[viewing]") {
  const auto v = three();
  const auto l = viewing::links(v);
  REQUIRE(l.size() == 3 + 3);
  // Relay to tracker 1: certain estimate 900 m away, R = 1000 m -> 1; tracker 2 has no
  // estimate: its truth, 1500 m -> 0; tracker 3: the disk of radius 500 around 400 m
  // lies inside R (400 + 500 <= 1000) -> 1.
  CHECK(l[0].probability == 1.0);
  CHECK(l[1].probability == 0.0);
  CHECK(l[2].probability == 1.0);
  // Tracker 1 - tracker 3: 1300 m apart, a disk of 500 m: partly in range, strictly between.
  const auto p13 = std::find_if(l.begin(), l.end(), [](const auto& x) { return x.a == 1 && x.b == 3; });
  REQUIRE(p13 != l.end());
  CHECK(p13->probability > 0.0);
  CHECK(p13->probability < 1.0);
  const auto c0 = viewing::probability_color(0.0), c1 = viewing::probability_color(1.0);
  CHECK((c0.r == 1.0 && c0.g == 0.0));
  CHECK((c1.r == 0.0 && c1.g == 1.0));
}

TEST_CASE("viewer scene: a SceneUpdate with the relay, each tracker and the links at their positions", "[viewing]") {
  const auto v = three();
  const json j = json::parse(viewing::scene_update_json(v));
  REQUIRE(j["deletions"].empty());
  const auto& e = j["entities"];
  REQUIRE(e.size() == 1 + 3 + 1);
  CHECK(e[0]["id"] == "relay");
  CHECK(e[0]["frame_id"] == "mission");
  CHECK(e[0]["timestamp"]["sec"] == 14);
  CHECK(e[0]["timestamp"]["nsec"] == 250000000);
  CHECK(e[0]["cubes"][0]["pose"]["orientation"]["z"].get<double>() == Approx(std::sin(0.25)));
  CHECK(e[0]["lines"][0]["points"].size() == 48);  // the range circle
  CHECK(std::hypot(e[0]["lines"][0]["points"][10]["x"].get<double>(), e[0]["lines"][0]["points"][10]["y"].get<double>()) ==
        Approx(1000.0).margin(0.01));
  CHECK(e[1]["id"] == "tracker1");
  CHECK(e[1]["spheres"].size() == 2);  // truth and estimate
  CHECK(e[1]["spheres"][0]["pose"]["position"]["x"] == 900.0);
  CHECK(e[2]["spheres"].size() == 1);  // no estimate yet
  // Tracker 1 heard this step, tracker 2 not: its outage shows (pale, labelled).
  CHECK(e[1]["texts"][0]["text"] == "tracker1");
  CHECK(e[1]["spheres"][0]["color"]["b"] == 1.0);
  CHECK(e[2]["texts"][0]["text"] == "tracker2 (not heard)");
  CHECK(e[2]["spheres"][0]["color"]["a"] == 0.6);
  CHECK(e[3]["spheres"][1]["size"]["x"] == 1000.0);  // the estimate's uncertainty disk, diameter 2 r
  const auto& links = e[4];
  CHECK(links["id"] == "links");
  CHECK(links["lines"][0]["type"] == 2);  // LINE_LIST
  CHECK(links["lines"][0]["points"].size() == 12);
  CHECK(links["lines"][0]["colors"].size() == 12);
  CHECK(links["metadata"][1]["key"] == "p_relay_tracker2");
  CHECK(links["metadata"][1]["value"] == "0.0000");
  CHECK(links["lines"][0]["points"][3]["y"] == 1500.0);  // relay-tracker2 ends at tracker 2's truth
}

TEST_CASE("viewer with several relays: every live relay linked to the trackers and the others, a dead one grey and unlinked",
          "[viewing][fleet]") {
  auto v = three();
  v.more_relays = {{"relay2", {1000.0, 1500.0}, 0.0, true}, {"relay3", {5000.0, 5000.0}, 1.0, false}};
  const auto l = viewing::links(v);
  // Live relays 1 and 2 (nodes 0 and 4): 2 x 3 relay-tracker links, 3 tracker-tracker, 1 relay-relay.
  REQUIRE(l.size() == 6 + 3 + 1);
  const auto find = [&](std::size_t a, std::size_t b) {
    const auto it = std::find_if(l.begin(), l.end(), [&](const auto& x) { return x.a == a && x.b == b; });
    REQUIRE(it != l.end());
    return it->probability;
  };
  CHECK(find(2, 4) == 1.0);  // relay 2 - tracker 2 (its truth, no estimate): exactly R apart
  CHECK(find(1, 4) == 0.0);  // relay 2 - tracker 1 (its estimate at (900, 0)): 1503 m, beyond R
  CHECK(find(0, 4) == 0.0);  // relay 1 - relay 2: 1803 m, certain positions
  for (const auto& x : l) CHECK(x.b != 5);  // relay 3 is dead: no links
  const json j = json::parse(viewing::scene_update_json(v));
  const auto& e = j["entities"];
  REQUIRE(e.size() == 3 + 3 + 1);
  CHECK(e[0]["texts"][0]["text"] == "relay1");
  CHECK(e[1]["id"] == "relay2");
  CHECK(e[1]["cubes"][0]["pose"]["position"]["y"] == 1500.0);
  CHECK(e[1]["lines"].size() == 1);  // its range circle
  CHECK(e[2]["id"] == "relay3");
  CHECK(e[2]["texts"][0]["text"] == "relay3 (dead)");
  CHECK(e[2]["lines"].empty());
  CHECK(e[2]["cubes"][0]["color"]["r"] == 0.5);
  CHECK(e[2]["metadata"][0]["value"] == "false");
  CHECK(e[6]["lines"][0]["points"].size() == 20);  // ten links, two ends each
  // Relay 1 dead too: only relay 2's links and the trackers' own remain.
  v.relay_alive = false;
  CHECK(viewing::links(v).size() == 3 + 3);
}

TEST_CASE("viewer recording of a two-relay trace row: relay 2 drawn from its columns, alive as the row says, with its own fix",
          "[viewing][fleet]") {
  sim::TraceRow row;
  row.step = 3;
  row.t_s = 6.0;
  row.relays = {{{10.0, 20.0}, 0.1, 30.0}, {{-500.0, 40.0}, 0.2, 0.0}};
  row.relay = row.relays.front();
  row.relay_alive = {true, false};
  row.truth_m = {{0.0, 0.0}};
  row.estimate_m = {{1.0, 1.0}};
  row.heard = {true};
  const auto v = viewing::step_view(row, {1}, 1000.0);
  CHECK(v.relay_alive);
  REQUIRE(v.more_relays.size() == 1);
  CHECK(v.more_relays[0].name == "relay2");
  CHECK(v.more_relays[0].position_m == viewing::Vec2(-500.0, 40.0));
  CHECK_FALSE(v.more_relays[0].alive);
  // One relay: nothing more (the one-relay row leaves `relays` empty).
  sim::TraceRow one = row;
  one.relays.clear();
  one.relay_alive.clear();
  CHECK(viewing::step_view(one, {1}, 1000.0).more_relays.empty());
  // The viewer file gives each relay its location fix channel.
  std::ostringstream out;
  {
    viewing::ViewerWriter w(out, autopilot::LocalProjection({47.0, 8.0, 400.0}), 0.0, "test");
    CHECK_THROWS_AS(w.step(v), std::logic_error);  // no start time: no message dated 1970
    w.start_at(1766361600ULL * 1000000000ULL);
    w.step(v);
    w.close();
  }
  CHECK(out.str().find("/relay/fix") != std::string::npos);
  CHECK(out.str().find("/relay2/fix") != std::string::npos);
}

TEST_CASE("viewer fixes: north of the origin along its meridian by the arc length", "[viewing]") {
  const autopilot::LocalProjection origin({47.0, 8.0, 400.0});
  const json j = json::parse(viewing::location_fix_json(3.0, "tracker1", origin, {0.0, 10000.0}, 120.0));
  CHECK(j["frame_id"] == "tracker1");
  CHECK(j["latitude"].get<double>() == Approx(47.0 + 10000.0 / autopilot::kEarthRadius_m * 180.0 / M_PI).epsilon(1e-12));
  CHECK(j["longitude"].get<double>() == Approx(8.0).epsilon(1e-12));
  CHECK(j["altitude"] == 520.0);
  CHECK(j["position_covariance"].size() == 9);
  CHECK(j["position_covariance_type"] == 0);
}

TEST_CASE("viewer schemas are JSON with Foxglove's type names", "[viewing]") {
  const json s = json::parse(viewing::scene_update_jsonschema());
  CHECK(s["title"] == "foxglove.SceneUpdate");
  CHECK(s["properties"]["entities"]["items"]["properties"].contains("lines"));
  const json f = json::parse(viewing::location_fix_jsonschema());
  CHECK(f["title"] == "foxglove.LocationFix");
}

TEST_CASE("viewer trails: every UAV's path in order, the last N steps, thinned past the cap, drawn as one LINE_STRIP each", "[viewing]") {
  viewing::TrailKeeper keep;
  viewing::StepView v = three();
  for (int k = 0; k < 5; ++k) {
    v.relay_m = {100.0 * k, 0.0};
    keep.add(v);
  }
  REQUIRE(v.trails.size() == 4);  // relay, trackers 1, 2, 3
  CHECK(v.trails[0].id == "relay");
  CHECK(v.trails[0].relay);
  CHECK(v.trails[3].id == "tracker3");
  CHECK_FALSE(v.trails[3].relay);
  REQUIRE(v.trails[0].points_m.size() == 5);
  for (int k = 0; k < 5; ++k) CHECK(v.trails[0].points_m[static_cast<std::size_t>(k)].x() == 100.0 * k);
  const json scene = json::parse(viewing::scene_update_json(v));
  const auto trails = std::find_if(scene["entities"].begin(), scene["entities"].end(), [](const json& e) { return e["id"] == "trails"; });
  REQUIRE(trails != scene["entities"].end());
  REQUIRE((*trails)["lines"].size() == 4);
  CHECK((*trails)["lines"][0]["type"] == 0);  // LINE_STRIP
  CHECK((*trails)["lines"][0]["points"].size() == 5);
  CHECK((*trails)["lines"][0]["points"][4]["x"] == 400.0);
  CHECK((*trails)["metadata"][3]["value"] == "tracker3");

  viewing::TrailKeeper last3(3);
  viewing::StepView w = three();
  for (int k = 0; k < 5; ++k) {
    w.relay_m = {static_cast<double>(k), 0.0};
    last3.add(w);
  }
  REQUIRE(w.trails[0].points_m.size() == 3);
  CHECK(w.trails[0].points_m.front().x() == 2.0);

  viewing::TrailKeeper capped(0, 8);
  viewing::StepView c = three();
  for (int k = 0; k < 9; ++k) {
    c.relay_m = {static_cast<double>(k), 0.0};
    capped.add(c);
  }
  // 9 points past a cap of 8: the older half (0..3) thinned to 0, 2; the newest kept whole.
  std::vector<double> xs;
  for (const auto& p : c.trails[0].points_m) xs.push_back(p.x());
  CHECK(xs == std::vector<double>{0, 2, 4, 5, 6, 7, 8});
  // The recorder's scenes carry no trails (its StepView has none): no trails entity.
  const json plain = json::parse(viewing::scene_update_json(three()));
  CHECK(std::none_of(plain["entities"].begin(), plain["entities"].end(), [](const json& e) { return e["id"] == "trails"; }));
}

TEST_CASE("viewer timeline: one character per step from step 0, whatever was drawn before the page joined", "[viewing]") {
  viewing::Timeline t(6);
  CHECK(json::parse(t.json()) == json{{"steps", 6}, {"codes", "......"}});
  viewing::StepView v = three();
  v.step = 0;
  v.graph_connected = true;
  t.add(v);
  v.step = 2;
  v.graph_connected = false;
  v.graph_feasible = true;
  t.add(v);
  v.step = 3;
  v.graph_feasible = false;
  t.add(v);
  CHECK(t.codes() == "2.10..");
  v.step = 7;  // past the announced steps: the timeline grows
  t.add(v);
  CHECK(json::parse(t.json()) == json{{"steps", 8}, {"codes", "2.10...0"}});
  CHECK(json::parse(viewing::timeline_jsonschema())["title"] == "uavrelay.Timeline");
}

TEST_CASE("viewer plan: each relay's path over its horizon as a LINE_STRIP from the relay, a sphere per waypoint", "[viewing]") {
  viewing::StepView v = three();
  v.plans = {{"relay", {{0.0, 0.0}, {100.0, 0.0}, {200.0, 50.0}}, true}};
  const json scene = json::parse(viewing::scene_update_json(v));
  const auto plan = std::find_if(scene["entities"].begin(), scene["entities"].end(), [](const json& e) { return e["id"] == "plan"; });
  REQUIRE(plan != scene["entities"].end());
  REQUIRE((*plan)["lines"].size() == 1);
  CHECK((*plan)["lines"][0]["type"] == 0);
  CHECK((*plan)["lines"][0]["points"].size() == 3);
  CHECK((*plan)["spheres"].size() == 2);  // the waypoints, not the relay's own position
  CHECK((*plan)["spheres"][1]["pose"]["position"]["y"] == 50.0);
  CHECK((*plan)["metadata"][0]["value"] == "relay");
}
