// The Foxglove WebSocket protocol pieces (tests/viewing/test-live checks a real server
// with the npm @foxglove/ws-protocol client).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <set>

#include "uavrelay/viewing/foxglove_ws.hpp"

using namespace uavrelay::viewing::ws;
using nlohmann::json;

TEST_CASE("ws: Message Data frames are opcode, subscription, timestamp, payload, little-endian", "[viewing][ws]") {
  const std::string f = message_data(0x01020304u, 0x1122334455667788ull, "xyz");
  REQUIRE(f.size() == 1 + 4 + 8 + 3);
  CHECK(static_cast<unsigned char>(f[0]) == 0x01);
  CHECK(static_cast<unsigned char>(f[1]) == 0x04);
  CHECK(static_cast<unsigned char>(f[4]) == 0x01);
  CHECK(static_cast<unsigned char>(f[5]) == 0x88);
  CHECK(static_cast<unsigned char>(f[12]) == 0x11);
  CHECK(f.substr(13) == "xyz");
}

TEST_CASE("ws: serverInfo and advertise carry what clients need", "[viewing][ws]") {
  const json info = json::parse(server_info_json("uavrelay-view", "42", {{"mission", "paper"}}));
  CHECK(info["op"] == "serverInfo");
  CHECK(info["capabilities"].empty());
  CHECK(info["metadata"]["mission"] == "paper");
  const json ad = json::parse(advertise_json({{3, "/relay/state", "cdr", "uavrelay_msgs/msg/RelayState", "module x {};", "ros2idl"}}));
  CHECK(ad["op"] == "advertise");
  CHECK(ad["channels"][0]["id"] == 3);
  CHECK(ad["channels"][0]["schemaEncoding"] == "ros2idl");
  CHECK(json::parse(status_json(1, "slow"))["level"] == 1);
}

TEST_CASE("ws: client messages parsed, anything else refused with a reason", "[viewing][ws]") {
  const auto s = parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  REQUIRE(std::holds_alternative<Subscribe>(s));
  CHECK(std::get<Subscribe>(s).subscriptions == std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, 3}, {1, 5}});
  const auto u = parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[1]})");
  REQUIRE(std::holds_alternative<Unsubscribe>(u));
  CHECK(std::get<Unsubscribe>(u).subscription_ids == std::vector<std::uint32_t>{1});
  CHECK(std::get<Unsupported>(parse_client_message(R"({"op":"getParameters","parameterNames":[]})")).op == "getParameters");
  for (const char* bad : {"", "[]", "{", R"({"op":3})", R"({"op":"subscribe"})", R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":3}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1}]})", R"({"op":"unsubscribe","subscriptionIds":["a"]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})"}) {
    INFO(bad);
    CHECK(std::holds_alternative<Malformed>(parse_client_message(bad)));
  }
}

TEST_CASE("ws outbox: a busy client gets the newest message of each channel, at most the rate", "[viewing][ws]") {
  Outbox o(10.0);  // 10 Hz per subscription
  CHECK(o.subscribe(7, 3).empty());
  CHECK(o.subscribe(8, 5).empty());
  CHECK_FALSE(o.subscribe(7, 9).empty());  // id in use
  CHECK_FALSE(o.subscribe(9, 3).empty());  // channel already subscribed
  o.offer(4, 1, "nobody subscribed");
  CHECK_FALSE(o.next(0.0));
  for (int i = 0; i < 100; ++i) o.offer(3, static_cast<std::uint64_t>(i), std::to_string(i).insert(0, 1, 's'));  // a burst while busy
  o.offer(5, 500, "plan");
  const auto a = o.next(0.0), b = o.next(0.0);
  REQUIRE((a && b));
  CHECK_FALSE(o.next(0.0));  // nothing else waits: 99 replaced, not queued
  CHECK(o.replaced() == 99);
  std::set<std::string> payloads{a->substr(13), b->substr(13)};
  CHECK(payloads == std::set<std::string>{"s99", "plan"});
  o.offer(3, 100, "s100");
  CHECK_FALSE(o.next(0.05));       // 50 ms after the last: not due at 10 Hz
  CHECK(o.next_due_s() == Approx(0.1));
  const auto c = o.next(0.1);
  REQUIRE(c);
  CHECK(c->substr(13) == "s100");
  o.unsubscribe(7);
  o.offer(3, 101, "gone");
  CHECK_FALSE(o.next(10.0));
  CHECK_FALSE(o.next_due_s());
  CHECK(o.sent() == 3);
}

TEST_CASE("ws outbox: round robin, so one busy channel does not starve another", "[viewing][ws]") {
  Outbox o(0.0);  // no rate limit
  o.subscribe(1, 10);
  o.subscribe(2, 20);
  std::vector<std::string> order;
  for (int round = 0; round < 3; ++round) {
    o.offer(10, 0, "a");
    o.offer(20, 0, "b");
    for (auto f = o.next(0.0); f; f = o.next(0.0)) order.push_back(f->substr(13));
  }
  CHECK(order == std::vector<std::string>{"a", "b", "a", "b", "a", "b"});
}
