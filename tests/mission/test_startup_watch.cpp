#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "uavrelay/mission/startup_watch.hpp"

using namespace uavrelay::mission;
using Catch::Matchers::Contains;

namespace {
// Matched counts only (readers, or writers whose every sample is acknowledged).
std::vector<EndpointState> counts(std::initializer_list<int> matched) {
  std::vector<EndpointState> s;
  for (int m : matched) s.push_back({m, true});
  return s;
}
}  // namespace

TEST_CASE("startup watch: a process rejoins when an endpoint stays short of its peers for rejoin_after_s",
          "[startup-watch]") {
  StartupWatch w(100.0, {10.0});
  w.add("rt/tracker1/truth", 1);
  w.add("rt/sim/step_done", 1);
  w.add("rt/sim/clock", 1);
  REQUIRE(w.size() == 3);
  // Matching takes a while at every start: nothing within the wait.
  REQUIRE_FALSE(w.poll(100.0, counts({0, 0, 0})).rejoin);
  const auto partly = w.poll(109.9, counts({1, 0, 1}));
  REQUIRE_FALSE(partly.rejoin);
  REQUIRE_FALSE(partly.settled);
  // The report writer is still unmatched 10 s after the start: rejoin, saying which.
  const auto v = w.poll(110.0, counts({1, 0, 1}));
  REQUIRE(v.rejoin);
  REQUIRE_THAT(*v.rejoin, Contains("rt/sim/step_done: 0 of 1 peers matched for 10 s"));
  REQUIRE(w.poll(110.5, counts({1, 1, 1})).settled);
}

TEST_CASE("startup watch: matched endpoints never make a process rejoin, a later loss waits anew", "[startup-watch]") {
  StartupWatch w(0.0, {10.0});
  w.add("rt/sim/clock", 5);
  w.add("optional", 0);
  for (double t = 0.0; t < 100.0; t += 0.5) {
    const auto v = w.poll(t, counts({5, 0}));
    REQUIRE_FALSE(v.rejoin);
    REQUIRE(v.settled);
    REQUIRE(v.probe.empty());  // nothing here is probed
  }
  REQUIRE(w.poll(100.0, counts({7, 3})).settled);  // more peers than needed (a viewer, ctl) is as good
  // One peer gone at 100 s (a process that died before the start): 10 s from then.
  REQUIRE_FALSE(w.poll(109.0, counts({4, 0})).rejoin);
  REQUIRE(w.poll(110.0, counts({4, 0})).rejoin);
  REQUIRE_THROWS(w.poll(111.0, counts({4})));  // one state per endpoint
}

TEST_CASE("startup watch: a writer probes once its readers matched and settles only when the probe is acknowledged",
          "[startup-watch]") {
  StartupWatch w(0.0, {10.0, 5.0});
  const auto truth = w.add("rt/tracker1/truth", 1, true);
  w.add("rt/sim/clock", 1);
  // No reader yet: nothing to probe.
  auto v = w.poll(0.0, {{0, true}, {1, true}});
  REQUIRE(v.probe.empty());
  REQUIRE_FALSE(v.settled);
  // Matched: probe now, and not settled until the probe is acknowledged (the writer's
  // state is read before the caller writes it, so it still says acked).
  v = w.poll(1.0, {{1, true}, {1, true}});
  REQUIRE(v.probe == std::vector<std::size_t>{truth});
  REQUIRE_FALSE(v.settled);
  v = w.poll(1.1, {{1, false}, {1, true}});  // written, not yet acknowledged
  REQUIRE(v.probe.empty());
  REQUIRE_FALSE(v.settled);
  REQUIRE_FALSE(v.rejoin);
  v = w.poll(1.2, {{1, true}, {1, true}});
  REQUIRE(v.probe.empty());  // once per reader set: no second probe
  REQUIRE(v.settled);
  // Settled stays settled while nothing changes, also when later samples are pending.
  REQUIRE(w.poll(2.0, {{1, false}, {1, true}}).settled);
  // A second reader matches (a viewer, a restarted recorder): probe again for it.
  v = w.poll(3.0, {{2, true}, {1, true}});
  REQUIRE(v.probe == std::vector<std::size_t>{truth});
  REQUIRE_FALSE(w.poll(3.5, {{2, false}, {1, true}}).settled);
  REQUIRE(w.poll(4.0, {{2, true}, {1, true}}).settled);
}

TEST_CASE("startup watch: a probe matched readers never acknowledge (keys never arrived) makes the process rejoin",
          "[startup-watch]") {
  StartupWatch w(0.0, {10.0, 5.0});
  w.add("rt/relay/state", 1, true);
  REQUIRE(w.poll(2.0, {{1, true}}).probe.size() == 1);
  for (double t = 2.1; t < 6.95; t += 0.1) {
    const auto v = w.poll(t, {{1, false}});
    REQUIRE_FALSE(v.rejoin);
    REQUIRE_FALSE(v.settled);
    REQUIRE(v.probe.empty());
  }
  const auto v = w.poll(7.0, {{1, false}});
  REQUIRE(v.rejoin);
  REQUIRE_THAT(*v.rejoin, Contains("rt/relay/state: start probe not acknowledged by its 1 matched reader for 5 s"));
  // The matched counts alone would never have said so: the same counts, acked, settle.
  StartupWatch counts_only(0.0, {10.0, 5.0});
  counts_only.add("rt/relay/state", 1, true);
  (void)counts_only.poll(2.0, {{1, true}});
  REQUIRE(counts_only.poll(100.0, {{1, true}}).settled);
}
