// Replaying a recording (uavrelay-view --replay): the player's pacing, pause, seek and
// rate against the times computed by hand; the commands clients send; a recorded scene
// read back to its positions and given trails; the mission metadata both recordings
// carry, round trip and refusals. (tests/viewing/test-live replays a recorded mission
// to @foxglove/ws-protocol and to the page in headless Chromium.)
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "uavrelay/viewing/foxglove_ws.hpp"
#include "uavrelay/viewing/recording.hpp"
#include "uavrelay/viewing/replay.hpp"
#include "uavrelay/viewing/scene.hpp"

using namespace uavrelay;
using viewing::Player;
using viewing::ReplayCommand;
using Kind = viewing::ReplayCommand::Kind;
using nlohmann::json;

namespace {
// Ten frames, steps 0..9, 2 s apart.
Player ten(double rate, double now_s) {
  std::vector<double> t;
  std::vector<std::int64_t> s;
  for (int k = 0; k < 10; ++k) {
    t.push_back(2.0 * k);
    s.push_back(k);
  }
  return Player(t, s, rate, now_s);
}
bool same(const Player::Reached& r, bool restart, std::size_t from, std::size_t to) { return r.restart == restart && r.from == from && r.to == to; }
}  // namespace

TEST_CASE("replay player: frame k due (t_k - t_0) / rate after the start, each given out once, in order", "[viewing][replay]") {
  Player p = ten(4.0, 100.0);  // 2 s of mission per 0.5 s of wall time
  REQUIRE(same(p.advance(100.0), false, 0, 1));  // frame 0 at once
  REQUIRE(same(p.advance(100.49), false, 1, 1));  // nothing new before 100.5
  REQUIRE(*p.next_due_s() == Approx(100.5));
  REQUIRE(same(p.advance(100.5), false, 1, 2));
  REQUIRE(same(p.advance(101.75), false, 2, 4));  // late: frames 2 and 3 (3 due at 101.5) together
  REQUIRE(p.step() == 3);
  REQUIRE(same(p.advance(200.0), false, 4, 10));
  REQUIRE(p.ended());
  REQUIRE_FALSE(p.next_due_s());
  REQUIRE(json::parse(p.state_json()) == json{{"playing", false}, {"ended", true}, {"rate", 4.0}, {"step", 9},
                                              {"first_step", 0}, {"last_step", 9}, {"frames", 10}});
}

TEST_CASE("replay player: pause holds the frame, play keeps the spacing from it, a rate change applies from now", "[viewing][replay]") {
  Player p = ten(1.0, 0.0);
  REQUIRE(same(p.advance(2.0), false, 0, 2));  // frames 0, 1
  p.apply({Kind::kPause}, 2.5);
  REQUIRE_FALSE(p.next_due_s());
  REQUIRE(same(p.advance(50.0), false, 2, 2));  // nothing while paused
  REQUIRE_FALSE(json::parse(p.state_json())["playing"].get<bool>());
  p.apply({Kind::kPlay}, 50.0);
  REQUIRE(*p.next_due_s() == Approx(52.0));  // frame 2 two seconds after frame 1 was resumed from
  REQUIRE(same(p.advance(52.0), false, 2, 3));
  p.apply({Kind::kRate, 0, 10.0}, 53.0);  // from frame 2 (t = 4) at 53: frame 3 (t = 6) at 53.2
  REQUIRE(*p.next_due_s() == Approx(53.2));
  REQUIRE(same(p.advance(53.2), false, 3, 4));
  REQUIRE(p.rate() == 10.0);
}

TEST_CASE("replay player: a seek draws its step at once, forward passes the frames between, back starts the trails again", "[viewing][replay]") {
  Player p = ten(1.0, 0.0);
  REQUIRE(same(p.advance(0.0), false, 0, 1));
  p.apply({Kind::kSeek, 6, 1.0}, 1.0);
  REQUIRE(same(p.advance(1.0), false, 1, 7));  // frames 1..6 passed, 6 drawn
  REQUIRE(p.step() == 6);
  REQUIRE(*p.next_due_s() == Approx(3.0));  // frame 7 two seconds after the seek
  p.apply({Kind::kPause}, 1.5);
  p.apply({Kind::kSeek, 2, 1.0}, 2.0);  // back, while paused: drawn, still paused
  REQUIRE(same(p.advance(2.0), true, 0, 3));
  REQUIRE_FALSE(p.playing());
  p.apply({Kind::kSeek, 2, 1.0}, 2.5);  // the same step again: drawn again, trails from the start
  REQUIRE(same(p.advance(2.5), true, 0, 3));
  p.apply({Kind::kSeek, 99, 1.0}, 3.0);  // past the end: the last frame
  REQUIRE(same(p.advance(3.0), false, 3, 10));
  REQUIRE(p.ended());
  p.apply({Kind::kPlay}, 4.0);  // play at the end: again from the start
  REQUIRE(same(p.advance(4.0), true, 0, 1));
  REQUIRE(p.playing());
}

TEST_CASE("replay player: a seek lands on the first frame at or after the step (steps a recording lacks)", "[viewing][replay]") {
  Player p({0.0, 2.0, 8.0, 10.0}, {0, 1, 4, 5}, 1.0, 0.0);  // steps 2 and 3 not recorded
  p.apply({Kind::kSeek, 2, 1.0}, 0.0);
  REQUIRE(same(p.advance(0.0), false, 0, 3));
  REQUIRE(p.step() == 4);
  REQUIRE_THROWS_AS(Player({}, {}, 1.0, 0.0), std::invalid_argument);
  REQUIRE_THROWS_AS(Player({2.0, 1.0}, {0, 1}, 1.0, 0.0), std::invalid_argument);
  REQUIRE_THROWS_AS(Player({0.0}, {0}, 0.0, 0.0), std::invalid_argument);
}

TEST_CASE("replay commands: play, pause, seek and rate parsed, anything else refused with the reason", "[viewing][replay]") {
  const auto ok = [](const std::string& s) { return std::get<ReplayCommand>(viewing::parse_replay_command(s)); };
  const auto refused = [](const std::string& s) { return std::get<std::string>(viewing::parse_replay_command(s)); };
  REQUIRE(ok(R"({"command":"play"})").kind == Kind::kPlay);
  REQUIRE(ok(R"({"command":"pause"})").kind == Kind::kPause);
  const auto seek = ok(R"({"command":"seek","step":120})");
  REQUIRE((seek.kind == Kind::kSeek && seek.step == 120));
  const auto rate = ok(R"({"command":"rate","rate":25.5})");
  REQUIRE((rate.kind == Kind::kRate && rate.rate == 25.5));
  REQUIRE_THAT(refused("nope"), Catch::Contains("JSON object"));
  REQUIRE_THAT(refused(R"({"command":"rewind"})"), Catch::Contains("unknown replay command \"rewind\""));
  REQUIRE_THAT(refused(R"({"command":"seek","step":-1})"), Catch::Contains("step"));
  REQUIRE_THAT(refused(R"({"command":"seek","step":1.5})"), Catch::Contains("step"));
  REQUIRE_THAT(refused(R"({"command":"rate","rate":0})"), Catch::Contains("0.01 to 10000"));
  REQUIRE_THAT(refused(R"({"step":3})"), Catch::Contains("\"command\""));
}

TEST_CASE("replay of a viewer recording: a scene read back to its step, score and positions, and drawn again with trails", "[viewing][replay]") {
  viewing::StepView v;
  v.step = 41;
  v.t_s = 82.5;
  v.range_m = 5000.0;
  v.relay_m = {120.25, -30.5};
  v.relay_alive = false;
  v.more_relays = {{"relay2", {10.0, 20.0}, 0.3, true}};
  v.graph_connected = false;
  v.graph_feasible = true;
  v.star_connected = false;
  v.trackers = {{3, {900.0, 1.0}, viewing::Vec2(880.0, 0.0), 40.0, true, true}, {7, {-5.5, 1500.0}, std::nullopt, 0.0, false, false}};
  const std::string scene = viewing::scene_update_json(v);
  std::string why;
  const auto back = viewing::scene_positions(scene, why);
  REQUIRE(back);
  CHECK(back->step == 41);
  CHECK(back->t_s == Approx(82.5));
  CHECK(back->relay_m.isApprox(v.relay_m));
  CHECK_FALSE(back->relay_alive);
  REQUIRE(back->more_relays.size() == 1);
  CHECK(back->more_relays[0].name == "relay2");
  CHECK(back->more_relays[0].position_m.isApprox(viewing::Vec2(10.0, 20.0)));
  CHECK((back->graph_feasible && !back->graph_connected && !back->star_connected));
  REQUIRE(back->trackers.size() == 2);
  CHECK((back->trackers[0].id == 3 && back->trackers[0].truth_m.isApprox(viewing::Vec2(900.0, 1.0)) && back->trackers[0].heard));
  CHECK((back->trackers[1].id == 7 && !back->trackers[1].heard && !back->trackers[1].truth_known));
  // Trails into the recorded scene: the scene the live view draws with the same trails.
  viewing::TrailKeeper keeper;
  viewing::StepView earlier = *back;
  earlier.relay_m = {0.0, 0.0};
  keeper.pass(earlier);
  viewing::StepView with = *back;
  keeper.add(with);
  viewing::StepView live = v;
  live.trails = with.trails;
  REQUIRE(json::parse(viewing::with_trails(scene, with)) == json::parse(viewing::scene_update_json(live)));
  // A second time replaces the trails entity, it does not add one.
  const json twice = json::parse(viewing::with_trails(viewing::with_trails(scene, with), with));
  REQUIRE(std::count_if(twice["entities"].begin(), twice["entities"].end(), [](const json& e) { return e["id"] == "trails"; }) == 1);
  REQUIRE_FALSE(viewing::scene_positions(R"({"entities":[]})", why));
  REQUIRE(why == "no relay entity");
  REQUIRE_FALSE(viewing::scene_positions("[1]", why));
}

TEST_CASE("recording metadata: the mission a replay needs, round trip, and a malformed key named", "[viewing][replay]") {
  const viewing::MissionInfo i{{1, 2, 17}, 2, 8000.0, 2.0, 331, 10.0, std::string("swarm_a"), std::string("1"), std::string("bridge"), 2,
                               autopilot::Geodetic{47.3977, 8.5456, 488.0}, 100.0 / 3.0};
  const auto m = viewing::to_metadata(i);
  const viewing::MissionInfo back = viewing::mission_info(m);
  CHECK(back.roster == i.roster);
  CHECK(back.relays == 2);
  CHECK(back.range_m == 8000.0);
  CHECK(back.steps == 331);
  CHECK(back.mission_namespace == "swarm_a");
  CHECK(back.algorithm == "bridge");
  CHECK(back.horizon == 2);
  CHECK(back.up_m == i.up_m);  // %.17g: exact
  REQUIRE(back.origin);
  CHECK(back.origin->lat_deg == 47.3977);
  CHECK(back.origin->alt_m == 488.0);
  auto bad = m;
  bad["roster"] = "1,,2";
  REQUIRE_THROWS_WITH(viewing::mission_info(bad), Catch::Contains("roster"));
  bad = m;
  bad.erase("range_m");
  REQUIRE_THROWS_WITH(viewing::mission_info(bad), Catch::Contains("no range_m"));
  bad = m;
  bad["step_s"] = "2s";
  REQUIRE_THROWS_WITH(viewing::mission_info(bad), Catch::Contains("step_s is not a number"));
  bad = m;
  bad["origin"] = "47.3,8.5";
  REQUIRE_THROWS_WITH(viewing::mission_info(bad), Catch::Contains("origin"));
  bad = m;
  bad["origin"] = "";
  REQUIRE_FALSE(viewing::mission_info(bad).origin);
}

TEST_CASE("ws: clientPublish and time for a replay: serverInfo says so, client channels and messages parsed", "[viewing][ws][replay]") {
  const json info = json::parse(viewing::ws::server_info_json("v", "1", {{"replay", "true"}}, {"clientPublish", "time"}));
  REQUIRE(info["capabilities"] == json{"clientPublish", "time"});
  REQUIRE(info["supportedEncodings"] == json{"json"});
  REQUIRE(json::parse(viewing::ws::server_info_json("v", "1"))["supportedEncodings"].empty());
  const std::string t = viewing::ws::time_message(0x0102030405060708ULL);
  REQUIRE(t == std::string("\x02\x08\x07\x06\x05\x04\x03\x02\x01", 9));
  const auto a = std::get<viewing::ws::ClientAdvertise>(viewing::ws::parse_client_message(
      R"({"op":"advertise","channels":[{"id":5,"topic":"/viewer/replay_control","encoding":"json","schemaName":"uavrelay.ReplayCommand"}]})"));
  REQUIRE(a.channels.size() == 1);
  CHECK((a.channels[0].id == 5 && a.channels[0].topic == "/viewer/replay_control" && a.channels[0].schema_name == "uavrelay.ReplayCommand"));
  REQUIRE(std::get<viewing::ws::ClientUnadvertise>(viewing::ws::parse_client_message(R"({"op":"unadvertise","channelIds":[5]})")).channel_ids ==
          std::vector<std::uint32_t>{5});
  REQUIRE(std::holds_alternative<viewing::ws::Malformed>(viewing::ws::parse_client_message(R"({"op":"advertise","channels":[{"id":5}]})")));
  std::string why;
  const auto msg = viewing::ws::parse_client_binary(std::string("\x01\x05\x00\x00\x00{}", 7), why);
  REQUIRE(msg);
  CHECK((msg->channel_id == 5 && msg->payload == "{}"));
  REQUIRE_FALSE(viewing::ws::parse_client_binary(std::string("\x01\x05\x00", 3), why));
  REQUIRE_FALSE(viewing::ws::parse_client_binary(std::string("\x02\x05\x00\x00\x00", 5), why));
  REQUIRE_THAT(why, Catch::Contains("opcode 1"));
}
