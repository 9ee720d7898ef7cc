#include <catch2/catch.hpp>

#include "uavrelay/mission/radio_node.hpp"

using uavrelay::mission::RadioRelayTrack;

TEST_CASE("radio: step k is decided from the relay's state of k - 1, else the newest known (counted), else nothing",
          "[mission]") {
  RadioRelayTrack t;
  REQUIRE(t.ready(0));
  REQUIRE(t.basis(0)->relay_m == RadioRelayTrack::Vec2::Zero());
  REQUIRE_FALSE(t.ready(1));
  REQUIRE_FALSE(t.basis(1));  // no relay state at all: the mission cannot go on
  t.on_relay_state(0, {10.0, 20.0});
  REQUIRE(t.ready(1));
  const auto b1 = t.basis(1);
  REQUIRE((b1 && !b1->stale && b1->from_step == 0 && b1->relay_m == RadioRelayTrack::Vec2(10.0, 20.0)));
  // Step 2's wait ran out without the state of step 1: the newest known, stale.
  REQUIRE_FALSE(t.ready(2));
  const auto b2 = t.basis(2);
  REQUIRE((b2 && b2->stale && b2->from_step == 0));
  REQUIRE(t.stale_steps() == 1);
  // Late states still count for later steps; only the last 64 are kept.
  for (int k = 1; k <= 100; ++k) t.on_relay_state(k, {static_cast<double>(k), 0.0});
  REQUIRE(t.basis(101)->relay_m.x() == 100.0);
  REQUIRE(t.ready(40));   // state 39 kept
  REQUIRE_FALSE(t.ready(30));  // state 29 dropped (older than 64 steps)
  REQUIRE(t.stale_steps() == 1);
}
