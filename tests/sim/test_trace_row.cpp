#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <sstream>

#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/sim/scoring.hpp"
#include "uavrelay/sim/trace_row.hpp"

using uavrelay::mobility::RelayState;
using uavrelay::sim::EstimatePart;
using uavrelay::sim::RelayPart;
using uavrelay::sim::RowAssembler;
using Vec2 = uavrelay::mobility::Vec2;

namespace {
RelayPart part(Vec2 at, double speed, std::vector<std::optional<EstimatePart>> estimates, std::vector<bool> late = {}) {
  return {RelayState{at, 0.5, speed}, std::move(estimates), std::move(late)};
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
  auto r1 = rows.row(1, 2.0, truth, {RelayPart{std::nullopt, {e1, e2}, {}}, part({2100.0, 0.0}, 25.0, {f1, std::nullopt})});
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
  auto s1 = one.row(1, 2.0, truth, {RelayPart{std::nullopt, {e1, std::nullopt}, {}}});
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

// Real-time recordings (issue #35, item 4): telemetry due at a step that came after the
// relay fused it is marked per step and tracker (tracker<i>_late; with several relays
// relay<k>_tracker<i>_late too); rows without late parts have no such columns.
TEST_CASE("trace rows: late columns from what each relay missed, only where a part has them", "[sim]") {
  const double R = 1000.0;
  const std::vector<Vec2> truth{{0.0, 0.0}, {1500.0, 0.0}};
  const EstimatePart e{{1.0, 2.0}, 30.0, false, 2.0};
  RowAssembler one(1, R, false);
  const auto plain = one.row(0, 0.0, truth, {part({750.0, 0.0}, 20.0, {e, e})});
  REQUIRE(plain.late.empty());
  const auto late = one.row(1, 2.0, truth, {part({750.0, 0.0}, 20.0, {e, e}, {false, true})});
  REQUIRE(late.late == std::vector<bool>{false, true});
  REQUIRE(late.relay_late.empty());
  std::ostringstream csv;
  uavrelay::sim::write_trace_header(csv, 2, 1, true);
  uavrelay::sim::write_trace_row(csv, late);
  uavrelay::sim::write_trace_row(csv, plain);
  std::istringstream lines(csv.str());
  std::string header, row, row_plain;
  std::getline(lines, header), std::getline(lines, row), std::getline(lines, row_plain);
  REQUIRE(header.find(",tracker2_age_s,tracker1_late,tracker2_late,complete,missing") != std::string::npos);
  REQUIRE(std::count(header.begin(), header.end(), ',') == std::count(row.begin(), row.end(), ','));
  REQUIRE(row.substr(row.size() - std::string(",0,1,1,none").size()) == ",0,1,1,none");
  REQUIRE(std::count(row_plain.begin(), row_plain.end(), ',') + 2 == std::count(row.begin(), row.end(), ','));
  REQUIRE(uavrelay::sim::trace_header(2, 1).find("_late") == std::string::npos);

  // Two relays: the lead's late columns, and each relay's; a dead relay missed nothing.
  RowAssembler two(2, R, false);
  const auto both = two.row(0, 0.0, truth, {part({750.0, 0.0}, 20.0, {e, e}, {true, false}), part({900.0, 0.0}, 20.0, {e, e}, {true, true})});
  REQUIRE(both.late == std::vector<bool>{true, false});
  REQUIRE(both.relay_late == std::vector<std::vector<bool>>{{true, false}, {true, true}});
  const auto led_by_2 = two.row(1, 2.0, truth, {RelayPart{std::nullopt, {e, e}, {true, true}}, part({900.0, 0.0}, 20.0, {e, e}, {false, true})});
  REQUIRE(led_by_2.late == std::vector<bool>{false, true});
  REQUIRE(led_by_2.relay_late == std::vector<std::vector<bool>>{{false, false}, {false, true}});
  const std::string h2 = uavrelay::sim::trace_header(2, 2, true);
  REQUIRE(h2.find(",tracker1_late,tracker2_late,relay1_tracker1_late,relay1_tracker2_late,relay2_tracker1_late,relay2_tracker2_late,complete,missing") !=
          std::string::npos);
}
