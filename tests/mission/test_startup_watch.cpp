#include <catch2/catch.hpp>
#include <string>

#include "uavrelay/mission/startup_watch.hpp"

using namespace uavrelay::mission;
using Catch::Matchers::Contains;

TEST_CASE("startup watch: a process rejoins when an endpoint stays short of its peers for rejoin_after_s",
          "[startup-watch]") {
  StartupWatch w(100.0, {10.0});
  w.add("rt/tracker1/truth", 1);
  w.add("rt/sim/step_done", 1);
  w.add("rt/sim/clock", 1);
  REQUIRE(w.size() == 3);
  // Matching takes a while at every start: nothing within the wait.
  REQUIRE_FALSE(w.poll(100.0, {0, 0, 0}));
  REQUIRE_FALSE(w.poll(109.9, {1, 0, 1}));
  // The report writer is still unmatched 10 s after the start: rejoin, saying which.
  const auto why = w.poll(110.0, {1, 0, 1});
  REQUIRE(why);
  REQUIRE_THAT(*why, Contains("rt/sim/step_done: 0 of 1 peers matched for 10 s"));
}

TEST_CASE("startup watch: matched endpoints never make a process rejoin, a later loss waits anew", "[startup-watch]") {
  StartupWatch w(0.0, {10.0});
  w.add("rt/sim/clock", 5);
  w.add("optional", 0);
  for (double t = 0.0; t < 100.0; t += 0.5) REQUIRE_FALSE(w.poll(t, {5, 0}));
  REQUIRE_FALSE(w.poll(100.0, {7, 3}));  // more peers than needed (a viewer, ctl) is as good
  // One peer gone at 100 s (a process that died before the start): 10 s from then.
  REQUIRE_FALSE(w.poll(109.0, {4, 0}));
  REQUIRE(w.poll(110.0, {4, 0}));
  REQUIRE_THROWS(w.poll(111.0, {4}));  // one count per endpoint
}
