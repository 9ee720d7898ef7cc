#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "uavrelay/mobility/relay.hpp"

using namespace uavrelay::mobility;

TEST_CASE("default control set is the paper's 9 controls", "[mobility][relay]") {
  const ControlSet set;
  const auto u = set.controls();
  REQUIRE(u.size() == 9);
  REQUIRE(set.max_speed_mps() == 40.0);
  REQUIRE(set.max_turn_rad() == Approx(std::numbers::pi / 6));
  REQUIRE(u.front().turn_rad < 0.0);
  REQUIRE(u.front().speed_mps == 20.0);
  REQUIRE(u.back().speed_mps == 40.0);
  ControlSet bad;
  bad.speeds_mps.clear();
  REQUIRE_THROWS(bad.validate());
  bad = ControlSet{};
  bad.speeds_mps = {0.0};
  REQUIRE_THROWS(bad.validate());
}

TEST_CASE("relay step follows eq. 13-16", "[mobility][relay]") {
  RelayState s;
  s.position_m = Vec2(100, 200);
  s.heading_rad = std::numbers::pi / 4;
  const RelayState t = step_relay(s, {30.0, std::numbers::pi / 6}, 2.0);
  const double h = std::numbers::pi / 4 + std::numbers::pi / 6;
  REQUIRE(t.heading_rad == Approx(h));
  REQUIRE(t.position_m.x() == Approx(100 + 60 * std::cos(h)));
  REQUIRE(t.position_m.y() == Approx(200 + 60 * std::sin(h)));
  REQUIRE((t.position_m - s.position_m).norm() == Approx(60.0));
  REQUIRE(t.speed_mps == 30.0);
}

TEST_CASE("angles wrap into the half-open interval from -pi to pi", "[mobility][relay]") {
  REQUIRE(wrap_angle(3 * std::numbers::pi) == Approx(std::numbers::pi));
  REQUIRE(wrap_angle(-std::numbers::pi) == Approx(std::numbers::pi));
  REQUIRE(wrap_angle(0.5) == Approx(0.5));
  REQUIRE(wrap_angle(-7.0) == Approx(-7.0 + 2 * std::numbers::pi));
}
