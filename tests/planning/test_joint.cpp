// Several relays in the planner (issue 14): other relays as certain nodes of eq. 28,
// and the centralised two-relay search against brute force over every pair of
// sequences.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/geometry/link_probability.hpp"
#include "uavrelay/network/connectivity.hpp"
#include "uavrelay/planning/algorithms.hpp"
#include "uavrelay/planning/joint.hpp"
#include "prediction.hpp"

using namespace uavrelay;
using namespace uavrelay::planning;

using uavrelay::test::random_prediction;

TEST_CASE("another relay as a certain node: the stage is eq. 28 over the N + 2 nodes, by enumeration", "[planning][fleet]") {
  Rng rng(41);
  const double R = 1000.0;
  for (int trial = 0; trial < 30; ++trial) {
    HorizonPrediction p = random_prediction(rng, 1, 3, 1200.0, 10.0);
    const Vec2 other(rng.uniform(-1200, 1200), rng.uniform(-1200, 1200));
    HorizonPrediction with = p;
    add_certain_nodes(with, {{other}});
    REQUIRE(with.centers_m[0].size() == 4);
    REQUIRE(with.radii_m[0][3] == 0.0);
    MultiHopObjective obj(MultiHopTerminal::kMidpoint);
    obj.prepare(with, R);
    const Vec2 relay(rng.uniform(-1200, 1200), rng.uniform(-1200, 1200));
    // Node 0 this relay, 1..3 the trackers, 4 the other relay (radius 0): the same link model for every pair.
    std::vector<Vec2> c{relay};
    std::vector<double> r{0.0};
    for (int i = 0; i < 3; ++i) {
      c.push_back(p.centers_m[0][static_cast<std::size_t>(i)]);
      r.push_back(p.radii_m[0][static_cast<std::size_t>(i)]);
    }
    c.push_back(other);
    r.push_back(0.0);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(5, 5);
    for (int a = 0; a < 5; ++a) {
      for (int b = a + 1; b < 5; ++b) {
        const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
        m(a, b) = m(b, a) = geometry::tracker_link_probability(R, c[ua], r[ua], c[ub], r[ub]);
      }
    }
    REQUIRE(obj.stage(1, relay) == Approx(network::connectivity_probability_enumerate(m)).margin(1e-9));
  }
}

TEST_CASE("add_certain_nodes holds a short plan's last position and fills every table", "[planning][fleet]") {
  Rng rng(5);
  HorizonPrediction p = random_prediction(rng, 3, 2, 500.0, 10.0);
  p.lookahead_centers_m = p.centers_m.back();
  p.position_sigma_m.assign(3, std::vector<double>(2, 1.0));
  p.sample_age_s.assign(2, 0.0);
  add_certain_nodes(p, {{Vec2(1, 2), Vec2(3, 4)}});
  REQUIRE_NOTHROW(p.validate());
  REQUIRE(p.centers_m[0][2] == Vec2(1, 2));
  REQUIRE(p.centers_m[1][2] == Vec2(3, 4));
  REQUIRE(p.centers_m[2][2] == Vec2(3, 4));
  REQUIRE(p.lookahead_centers_m[2] == Vec2(3, 4));
  REQUIRE(p.position_sigma_m[2][2] == 0.0);
  REQUIRE_THROWS_AS(add_certain_nodes(p, {{}}), std::invalid_argument);
}

TEST_CASE("the joint two-relay search equals brute force over every pair of sequences", "[planning][fleet]") {
  Rng rng(77);
  PlannerSettings s;
  s.range_m = 900.0;
  for (int F : {1, 2}) {
    for (int trial = 0; trial < 4; ++trial) {
      HorizonPrediction pred = random_prediction(rng, F, 3, 1500.0, trial % 2 == 0 ? 0.0 : 8.0);
      const mobility::RelayState a{Vec2(rng.uniform(-300, 300), rng.uniform(-300, 300)), rng.uniform(-3, 3), 30.0};
      const mobility::RelayState b{Vec2(rng.uniform(-300, 300), rng.uniform(-300, 300)), rng.uniform(-3, 3), 30.0};
      ObjectivePlanner planner(std::make_unique<MultiHopObjective>(MultiHopTerminal::kNearestPoint));
      const JointPlan joint = plan_joint_pair(a, b, planner, pred, s);
      // Brute force: every A sequence x every B sequence, J by hand.
      const auto u = s.controls.controls();
      long sequences = 1;
      for (int k = 0; k < F; ++k) sequences *= static_cast<long>(u.size());
      REQUIRE(joint.sequences_a == sequences);
      // Sequence number `code` (first step the most significant digit) flown from `start`.
      const auto fly = [&](const mobility::RelayState& start, long code) {
        std::vector<std::size_t> digits(static_cast<std::size_t>(F));
        for (int k = F - 1; k >= 0; --k) {
          digits[static_cast<std::size_t>(k)] = static_cast<std::size_t>(code % static_cast<long>(u.size()));
          code /= static_cast<long>(u.size());
        }
        std::vector<mobility::RelayState> path;
        mobility::RelayState st = start;
        for (std::size_t d : digits) path.push_back(st = mobility::step_relay(st, u[d], s.step_s));
        return path;
      };
      double best = -std::numeric_limits<double>::infinity();
      for (long ia = 0; ia < sequences; ++ia) {
        std::vector<Vec2> pa;
        for (const auto& w : fly(a, ia)) pa.push_back(w.position_m);
        HorizonPrediction with = pred;
        add_certain_nodes(with, {pa});
        MultiHopObjective obj(MultiHopTerminal::kNearestPoint);
        obj.prepare(with, s.range_m);
        for (long ib = 0; ib < sequences; ++ib) {
          const auto pb = fly(b, ib);
          double j = 0.0;
          for (int k = 0; k < F; ++k) j += obj.stage(k + 1, pb[static_cast<std::size_t>(k)].position_m);
          j += obj.terminal(pb.back().position_m);
          best = std::max(best, j);
        }
      }
      REQUIRE(joint.a.objective_value == Approx(best).epsilon(1e-12).margin(1e-15));
      REQUIRE(joint.b.objective_value == joint.a.objective_value);
      REQUIRE(joint.a.waypoints.size() == static_cast<std::size_t>(F));
      // The decentralised pair (A alone on B's position, then B on A's plan) is never better.
      HorizonPrediction alone = pred;
      add_certain_nodes(alone, {{b.position_m}});
      const PlanResult pa = planner.plan(a, alone, s);
      std::vector<Vec2> a_path;
      for (const auto& w : pa.waypoints) a_path.push_back(w.position_m);
      HorizonPrediction after = pred;
      add_certain_nodes(after, {a_path});
      const PlanResult pb = planner.plan(b, after, s);
      REQUIRE(pb.objective_value <= joint.a.objective_value + 1e-12);
    }
  }
}
