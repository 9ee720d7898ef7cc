#include <catch2/catch.hpp>

#include <cmath>

#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/scoring.hpp"
#include "uavrelay/sim/trace_row.hpp"

using uavrelay::mobility::RelayState;
using uavrelay::sim::EstimatePart;
using uavrelay::sim::RelayPart;
using uavrelay::sim::RowAssembler;
using Vec2 = uavrelay::mobility::Vec2;

namespace {
RelayPart part(Vec2 at, double speed, std::vector<std::optional<EstimatePart>> estimates) {
  return {RelayState{at, 0.5, speed}, std::move(estimates)};
}
}  // namespace

TEST_CASE("trace rows: the lead relay's estimates, a dead relay held at speed 0, fleet or single scoring", "[sim]") {
  const double R = 1000.0;
  const std::vector<Vec2> truth{{0.0, 0.0}, {1500.0, 0.0}};
  const EstimatePart e1{{1.0, 2.0}, 30.0, true, 0.0}, e2{{1490.0, 5.0}, 40.0, false, 2.0};
  const EstimatePart f1{{3.0, 4.0}, 31.0, true, 0.0};
  RowAssembler rows(2, R, false);
  // Step 0: both alive; relay 1 leads.
  auto r0 = rows.row(0, 0.0, truth, {part({750.0, 0.0}, 20.0, {e1, e2}), part({2000.0, 0.0}, 25.0, {f1, std::nullopt})});
  REQUIRE(r0.relays.size() == 2);
  REQUIRE(r0.relay_alive == std::vector<bool>{true, true});
  REQUIRE(r0.relay.position_m == Vec2(750.0, 0.0));
  REQUIRE(r0.estimate_m[0] == Vec2(1.0, 2.0));
  REQUIRE(r0.estimate_radius_m[1] == 40.0);
  REQUIRE(r0.heard == std::vector<bool>{true, false});
  REQUIRE(r0.relay_heard[1] == std::vector<bool>{true, false});
  REQUIRE(std::isnan(r0.relay_age_s[1][1]));
  const auto fleet0 = uavrelay::sim::score_fleet(std::vector<Vec2>{{750.0, 0.0}, {2000.0, 0.0}}, truth, R);
  REQUIRE(r0.score.graph_connected == fleet0.graph_connected);
  REQUIRE(r0.score.graph_connected);  // relay 1 bridges both trackers
  // Step 1: relay 1 silent: held where it was at speed 0, not alive; relay 2 leads.
  auto r1 = rows.row(1, 2.0, truth, {RelayPart{std::nullopt, {e1, e2}}, part({2100.0, 0.0}, 25.0, {f1, std::nullopt})});
  REQUIRE(r1.relay_alive == std::vector<bool>{false, true});
  REQUIRE(r1.relays[0].position_m == Vec2(750.0, 0.0));
  REQUIRE(r1.relays[0].speed_mps == 0.0);
  REQUIRE(r1.relay.position_m == Vec2(750.0, 0.0));  // relay 1's columns, dead
  REQUIRE(r1.estimate_m[0] == Vec2(3.0, 4.0));       // relay 2's estimates
  REQUIRE(std::isnan(r1.estimate_m[1][0]));
  REQUIRE(r1.relay_heard[0] == std::vector<bool>{false, false});  // a dead relay heard nobody
  // Scored on the live relay only: relay 2 at 2100 reaches tracker 2, not tracker 1.
  REQUIRE_FALSE(r1.score.graph_connected);
  // Step 2: nobody alive: no estimates, trackers' own links only.
  auto r2 = rows.row(2, 4.0, truth, {RelayPart{}, RelayPart{}});
  REQUIRE(std::isnan(r2.estimate_m[0][0]));
  REQUIRE(r2.heard == std::vector<bool>{false, false});
  REQUIRE(r2.relays[1].position_m == Vec2(2100.0, 0.0));
  REQUIRE(r2.relays[1].speed_mps == 0.0);

  // One relay: its last state held as it was (speed kept), whatever estimates came, score_step.
  RowAssembler one(1, R, false);
  auto s0 = one.row(0, 0.0, truth, {part({750.0, 0.0}, 20.0, {e1, e2})});
  REQUIRE(s0.relays.empty());
  auto s1 = one.row(1, 2.0, truth, {RelayPart{std::nullopt, {e1, std::nullopt}}});
  REQUIRE(s1.relay.position_m == Vec2(750.0, 0.0));
  REQUIRE(s1.relay.speed_mps == 20.0);
  REQUIRE(s1.estimate_m[0] == Vec2(1.0, 2.0));
  REQUIRE(std::isnan(s1.estimate_m[1][0]));
  REQUIRE(s1.score.graph_connected == uavrelay::sim::score_step({750.0, 0.0}, truth, R).graph_connected);
  // One relay that may die (in process): rows of the fleet's form.
  RowAssembler mortal(1, R, true);
  auto m1 = mortal.row(0, 0.0, truth, {RelayPart{}});
  REQUIRE(m1.relay_alive == std::vector<bool>{false});
  REQUIRE_THROWS_AS(mortal.row(1, 2.0, truth, {}), std::invalid_argument);
}
