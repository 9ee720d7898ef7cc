// Several relays in process (issue 14): the coordination rules, scoring on the joint
// graph against brute force, a relay whose software dies and the survivor that takes
// its role, the centralised reference.
#include <catch2/catch.hpp>
#include <cmath>

#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/network/disk_graph.hpp"
#include "uavrelay/network/relay_bounds.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/sim/run.hpp"

#include <sstream>

using namespace uavrelay;
using namespace uavrelay::sim;

namespace {
mobility::Trajectory eight_trackers(int steps) {
  mobility::RandomFleetOptions o;
  o.trackers = 8;
  o.start_radius_m = 2000.0;
  o.steps = steps;
  return mobility::generate_trajectory(mobility::random_fleet(o, 8));
}

RunSettings fleet_settings(int relays, int horizon, double range_m) {
  RunSettings s;
  s.relay.algorithm = Algorithm::kBridge;
  s.relay.horizon_steps = horizon;
  s.relay.range_m = range_m;
  s.seed = 3;
  s.fleet.relays = relays;
  return s;
}

bool bfs_connected(const std::vector<Vec2>& nodes, double r) {
  if (nodes.empty()) return true;
  std::vector<char> seen(1, 1);  // node 0 first
  seen.resize(nodes.size(), 0);
  std::vector<std::size_t> todo{0};
  while (!todo.empty()) {
    const std::size_t a = todo.back();
    todo.pop_back();
    for (std::size_t b = 0; b < nodes.size(); ++b) {
      if (!seen[b] && (nodes[a] - nodes[b]).squaredNorm() <= r * r) {
        seen[b] = 1;
        todo.push_back(b);
      }
    }
  }
  return std::all_of(seen.begin(), seen.end(), [](char c) { return c != 0; });
}
}  // namespace

TEST_CASE("peers_for: the plans of this step as they are, older ones moved on, dead and stale ones left out", "[sim][fleet]") {
  std::vector<AnnouncedPlan> board(4);
  board[0] = {true, 10, {Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)}};  // made at this step
  board[1] = {true, 9, {Vec2(0, 1), Vec2(0, 2), Vec2(0, 3)}};   // one step old
  board[2] = {false, 10, {Vec2(5, 5)}};                         // dead
  board[3] = {true, 7, {Vec2(9, 9), Vec2(9, 8), Vec2(9, 7)}};   // three steps old: beyond its horizon
  const auto p = peers_for(1, 10, board);
  REQUIRE(p.size() == 1);
  REQUIRE(p[0].positions_m == std::vector<Vec2>{Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)});
  const auto q = peers_for(0, 10, board);
  REQUIRE(q.size() == 1);
  REQUIRE(q[0].positions_m == std::vector<Vec2>{Vec2(0, 2), Vec2(0, 3)});
  board[3].step = 8;  // two steps old: its last position
  REQUIRE(peers_for(0, 10, board).back().positions_m == std::vector<Vec2>{Vec2(9, 7)});
  board[0].step = -1;  // no plan yet
  REQUIRE(peers_for(1, 10, board).size() == 1);
}

TEST_CASE("score_fleet agrees with brute force on the joint graph", "[sim][fleet]") {
  const auto truth = eight_trackers(400);
  const double R = 3000.0;
  std::vector<Vec2> relays{Vec2(0, 0), Vec2(4000, 0), Vec2(-2500, 2500)};
  for (std::size_t k = 0; k < truth.steps(); k += 7) {
    const auto t = truth.positions_at(k);
    for (std::size_t K = 1; K <= 3; ++K) {
      const std::vector<Vec2> live(relays.begin(), relays.begin() + static_cast<std::ptrdiff_t>(K));
      std::vector<Vec2> all = live;
      all.insert(all.end(), t.begin(), t.end());
      const StepScore s = score_fleet(live, t, R);
      REQUIRE(s.graph_connected == bfs_connected(all, R));
      bool star = bfs_connected(live, R);
      for (const Vec2& p : t) {
        star = star && std::any_of(live.begin(), live.end(), [&](const Vec2& r) { return (p - r).norm() <= R; });
      }
      REQUIRE(s.star_connected == star);
      if (K == 2) REQUIRE(s.graph_feasible == (s.graph_connected || network::relays_feasible(t, R, 2)));
      REQUIRE((!s.graph_connected || s.graph_feasible));
    }
  }
}

TEST_CASE("two relays: deterministic, every relay in the trace, never worse connected than the bound allows", "[sim][fleet]") {
  const auto truth = eight_trackers(600);
  const RunSettings s = fleet_settings(2, 1, 3000.0);
  const RunResult a = run_online(truth, s), b = run_online(truth, s);
  std::ostringstream ta, tb;
  write_trace(ta, a, truth.trackers());
  write_trace(tb, b, truth.trackers());
  REQUIRE(ta.str() == tb.str());
  const std::string header = ta.str().substr(0, ta.str().find('\n'));
  REQUIRE(header.find(",relay_alive,relay2_x_m,relay2_y_m,relay2_heading_rad,relay2_speed_mps,relay2_alive,") != std::string::npos);
  // (v3) What every relay heard, relay by relay, before complete and missing.
  REQUIRE(header.find(",tracker8_age_s,relay1_tracker1_heard,relay1_tracker1_age_s,") != std::string::npos);
  REQUIRE(header.find(",relay2_tracker8_heard,relay2_tracker8_age_s,complete,missing") != std::string::npos);
  for (const TraceRow& r : a.rows) {
    REQUIRE(r.relays.size() == 2);
    // Both alive: each heard every tracker at every step (the ideal radio), and the
    // trace's heard/age are relay 1's.
    REQUIRE(r.relay_heard == std::vector<std::vector<bool>>(2, std::vector<bool>(8, true)));
    REQUIRE(r.relay_heard[0] == r.heard);
    REQUIRE(r.relay_age_s[0] == r.sample_age_s);
    REQUIRE(r.relay_age_s[1] == r.sample_age_s);  // (both fused the same samples: ages equal)
    REQUIRE(r.relay.position_m == r.relays[0].position_m);
    std::vector<Vec2> all{r.relays[0].position_m, r.relays[1].position_m};
    all.insert(all.end(), r.truth_m.begin(), r.truth_m.end());
    REQUIRE(r.score.graph_connected == bfs_connected(all, 3000.0));
    REQUIRE((!r.score.graph_connected || r.score.graph_feasible));
  }
  // One relay, default fleet settings: the one-relay engine (no relay columns, same rows).
  RunSettings one = s;
  one.fleet.relays = 1;
  const RunResult c = run_online(truth, one);
  REQUIRE(c.rows.front().relays.empty());
}

TEST_CASE("a relay whose software dies loiters and is no node, and the survivor takes its role", "[sim][fleet][handover]") {
  // Eight trackers spreading, R = 100 km, F = 1: two relays keep them connected longer
  // than one; relay 1 dies at step 1500, long before the network breaks (~ step 3000).
  const auto truth = eight_trackers(5120);
  RunSettings both = fleet_settings(2, 1, 100000.0);
  RunSettings dies = both;
  dies.fleet.dies_at_step[1] = 1500;
  RunSettings alone = fleet_settings(1, 1, 100000.0);
  const RunResult r2 = run_online(truth, both), rd = run_online(truth, dies), r1 = run_online(truth, alone);
  const auto connected_from = [](const RunResult& r, std::size_t k0) {
    long n = 0;
    for (std::size_t k = k0; k < r.rows.size(); ++k) n += r.rows[k].score.graph_connected ? 1 : 0;
    return n;
  };
  const mobility::RelayState at_death = rd.rows[1499].relays[0];
  for (std::size_t k = 0; k < rd.rows.size(); ++k) {
    const TraceRow& row = rd.rows[k];
    REQUIRE(row.relay_alive[0] == (k < 1500));
    REQUIRE(row.relay_alive[1]);
    if (k >= 1500) {
      REQUIRE(row.relays[0].position_m == at_death.position_m);  // the airframe loiters there
      REQUIRE(row.relays[0].speed_mps == 0.0);
      std::vector<Vec2> all{row.relays[1].position_m};  // the dead relay relays nothing
      all.insert(all.end(), row.truth_m.begin(), row.truth_m.end());
      REQUIRE(row.score.graph_connected == bfs_connected(all, 100000.0));
    }
  }
  // Up to the death the two runs are one.
  for (std::size_t k = 0; k < 1500; ++k) REQUIRE(rd.rows[k].relays[1].position_m == r2.rows[k].relays[1].position_m);
  const long after_dead = connected_from(rd, 1500), after_both = connected_from(r2, 1500), after_one = connected_from(r1, 1500);
  INFO("connected steps from 1500: two relays " << after_both << ", relay 1 dead " << after_dead << ", one relay " << after_one);
  // The survivor flies on nearly as a single relay would (measured: 1412 steps against
  // 1497; it starts from relay 2's place, not the centre), and losing a relay costs
  // connectivity against keeping both (1576).
  REQUIRE(after_dead >= after_one * 90 / 100);
  REQUIRE(after_dead < after_both);
  // The survivor left relay 2's old place: the network it keeps is not the one relay 1's loiter point held.
  REQUIRE((rd.rows.back().relays[1].position_m - r2.rows.back().relays[1].position_m).norm() > 1000.0);
}

TEST_CASE("the survivor re-plans for the new fleet at once: from the death on it flies as one relay from its own state and filters", "[sim][fleet][handover]") {
  // run_alone_from takes relay 2 out of the fleet at the step of the death and flies it
  // with the one-relay loop: an independent path. With the ideal radio and with a
  // lossless disk radio (same links either way) the survivor's flight is that, bit for bit.
  const auto truth = eight_trackers(700);
  for (const bool disk : {false, true}) {
    for (const int death : {100, 350, 600}) {
      RunSettings s = fleet_settings(2, 2, 3000.0);
      if (disk) {
        s.radio.kind = radio::RadioKind::kDisk;
        s.radio.range_m = 3000.0;
      }
      s.fleet.dies_at_step[1] = death;
      const RunResult fleet = run_online(truth, s);
      const RunResult alone = run_alone_from(truth, s, 1, static_cast<std::size_t>(death));
      REQUIRE(alone.rows.size() == truth.steps() - static_cast<std::size_t>(death));
      for (std::size_t j = 0; j < alone.rows.size(); ++j) {
        const TraceRow& a = alone.rows[j];
        const TraceRow& f = fleet.rows[static_cast<std::size_t>(death) + j];
        INFO("disk " << disk << ", death " << death << ", step " << a.step);
        REQUIRE(a.step == f.step);
        REQUIRE(a.relay.position_m == f.relays[1].position_m);
        REQUIRE(a.relay.heading_rad == f.relays[1].heading_rad);
        REQUIRE(a.score.graph_connected == f.score.graph_connected);
        REQUIRE(a.heard == f.relay_heard[1]);
      }
    }
  }
  RunSettings one = fleet_settings(1, 1, 3000.0);
  REQUIRE_THROWS_AS(run_alone_from(truth, one, 0, 10), std::invalid_argument);
  RunSettings two = fleet_settings(2, 1, 3000.0);
  two.fleet.dies_at_step[2] = 5;
  REQUIRE_THROWS_AS(run_alone_from(truth, two, 1, 10), std::invalid_argument);  // the survivor is dead by then
  REQUIRE_THROWS_AS(run_alone_from(truth, two, 0, 0), std::invalid_argument);
}

TEST_CASE("the centralised reference plans both relays and is run for two relays only", "[sim][fleet]") {
  const auto truth = eight_trackers(200);
  RunSettings s = fleet_settings(2, 1, 3000.0);
  s.fleet.coordination = Coordination::kJoint;
  const RunResult j = run_online(truth, s);
  REQUIRE(j.rows.size() == 200);
  for (const TraceRow& r : j.rows) REQUIRE((!r.score.graph_connected || r.score.graph_feasible));
  // Both relays fly the control set (one move of eq. 13-16 per step) ...
  const auto moves = s.relay.controls.controls();
  for (std::size_t k = 2; k < j.rows.size(); ++k) {
    for (std::size_t r = 0; r < 2; ++r) {
      const auto& from = j.rows[k - 1].relays[r];
      const auto& to = j.rows[k].relays[r];
      REQUIRE(std::any_of(moves.begin(), moves.end(), [&](const mobility::RelayControl& u) {
        return (mobility::step_relay(from, u, truth.step_s).position_m - to.position_m).norm() < 1e-6;
      }));
    }
  }
  // ... and the joint search is what moved them: the sequential relays fly otherwise.
  RunSettings seq = s;
  seq.fleet.coordination = Coordination::kSequential;
  const RunResult q = run_online(truth, seq);
  bool differs = false;
  for (std::size_t k = 0; k < j.rows.size(); ++k) {
    differs = differs || j.rows[k].relays[0].position_m != q.rows[k].relays[0].position_m ||
              j.rows[k].relays[1].position_m != q.rows[k].relays[1].position_m;
  }
  REQUIRE(differs);
  s.fleet.relays = 3;
  REQUIRE_THROWS_AS(run_online(truth, s), std::invalid_argument);
}

TEST_CASE("relays under a lossy disk radio fuse exactly what it delivers to each, from the relays' positions of the step before",
          "[sim][fleet][radio]") {
  const auto truth = eight_trackers(60);
  for (const bool relay2_dies : {false, true}) {
    RunSettings s = fleet_settings(2, 1, 3000.0);
    s.radio.kind = radio::RadioKind::kDisk;
    s.radio.range_m = 2000.0;
    s.radio.link_loss = 0.2;
    if (relay2_dies) s.fleet.dies_at_step = {{2, 30}};
    const RunResult run = run_online(truth, s);
    REQUIRE(run.rows.size() == 60);
    const radio::Radio link(s.radio);
    long delivered = 0, cut = 0, forwarded = 0;
    for (std::size_t k = 1; k < run.rows.size(); ++k) {
      const TraceRow& before = run.rows[k - 1];
      const TraceRow& row = run.rows[k];
      std::vector<std::optional<Vec2>> relays;
      for (std::size_t r = 0; r < 2; ++r) {
        const bool alive = !(relay2_dies && r == 1 && k >= 30);
        relays.push_back(alive ? std::optional<Vec2>(before.relays[r].position_m) : std::nullopt);
      }
      const auto d = radio::step_deliveries_to_relays(link, static_cast<std::int64_t>(k), relays, row.truth_m);
      for (std::size_t r = 0; r < 2; ++r) {
        for (std::size_t i = 0; i < truth.trackers(); ++i) {
          INFO("relay2 dies: " << relay2_dies << ", step " << k << ", relay " << r + 1 << ", tracker " << i + 1);
          REQUIRE(row.relay_heard[r][i] == d[r][i].delivered);
          delivered += d[r][i].delivered ? 1 : 0;
          cut += d[r][i].delivered ? 0 : 1;
          // Relay 1 heard a tracker farther than R from it: forwarded by trackers or relay 2.
          forwarded += r == 0 && d[r][i].delivered && (row.truth_m[i] - before.relays[0].position_m).norm() > 2000.0 ? 1 : 0;
        }
      }
    }
    // The radio mattered: some samples cut, some carried over more than one hop.
    CHECK(cut > 0);
    CHECK(delivered > cut);
    CHECK(forwarded > 0);
  }
}
