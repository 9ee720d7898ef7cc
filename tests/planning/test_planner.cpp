#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/geometry/link_probability.hpp"
#include "uavrelay/network/connectivity.hpp"
#include "uavrelay/planning/planner.hpp"

using namespace uavrelay;
using namespace uavrelay::planning;

namespace {
HorizonPrediction random_prediction(Rng& rng, int horizon, int n, double spread_m) {
  HorizonPrediction p;
  std::vector<Vec2> c;
  std::vector<Vec2> v;
  for (int i = 0; i < n; ++i) {
    c.emplace_back(rng.uniform(-spread_m, spread_m), rng.uniform(-spread_m, spread_m));
    v.emplace_back(rng.uniform(-30, 30), rng.uniform(-30, 30));
  }
  for (int t = 1; t <= horizon; ++t) {
    std::vector<Vec2> ct;
    std::vector<double> rt;
    for (int i = 0; i < n; ++i) {
      ct.push_back(c[static_cast<std::size_t>(i)] + 2.0 * t * v[static_cast<std::size_t>(i)]);
      rt.push_back(10.0 * v[static_cast<std::size_t>(i)].norm());
    }
    p.centers_m.push_back(ct);
    p.radii_m.push_back(rt);
  }
  return p;
}

// Brute force over all |U|^F sequences in lexicographic order; first maximum wins.
PlanResult brute_force(const mobility::RelayState& start, Objective& obj, const HorizonPrediction& pred,
                       const PlannerSettings& s) {
  obj.prepare(pred, s.range_m);
  const auto u = s.controls.controls();
  const int F = pred.steps();
  long total = 1;
  for (int k = 0; k < F; ++k) total *= static_cast<long>(u.size());
  PlanResult best;
  best.objective_value = -std::numeric_limits<double>::infinity();
  for (long code = 0; code < total; ++code) {
    std::vector<std::size_t> idx(static_cast<std::size_t>(F));
    long c = code;
    for (int k = F - 1; k >= 0; --k) {
      idx[static_cast<std::size_t>(k)] = static_cast<std::size_t>(c % static_cast<long>(u.size()));
      c /= static_cast<long>(u.size());
    }
    mobility::RelayState x = start;
    double j = 0.0;
    PlanResult r;
    for (int k = 0; k < F; ++k) {
      x = mobility::step_relay(x, u[idx[static_cast<std::size_t>(k)]], s.step_s);
      j += obj.stage(k + 1, x.position_m);
      r.controls.push_back(u[idx[static_cast<std::size_t>(k)]]);
      r.waypoints.push_back(x);
    }
    j += obj.terminal(x.position_m);
    if (j > best.objective_value) {
      best = r;
      best.objective_value = j;
    }
  }
  return best;
}

std::unique_ptr<Objective> make(int which) {
  if (which == 0) return std::make_unique<SingleHopObjective>(1e-6);
  if (which == 1) return std::make_unique<MultiHopObjective>(MultiHopTerminal::kNearestPoint, 1e-6);
  return std::make_unique<MultiHopObjective>(MultiHopTerminal::kMidpoint, 1e-6);
}
}  // namespace

TEST_CASE("planner finds the brute-force optimum with the same tie-break", "[planning][property]") {
  Rng rng(31);
  PlannerSettings s;
  s.range_m = 1000.0;
  int fractional = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int F = 1 + trial % 3;
    const int n = 2 + trial % 3;
    const auto pred = random_prediction(rng, F, n, 900.0);
    mobility::RelayState start;
    start.heading_rad = rng.uniform(-3, 3);
    for (int which = 0; which < 3; ++which) {
      for (bool bb : {false, true}) {
        s.branch_and_bound = bb;
        auto a = make(which);
        auto b = make(which);
        const PlanResult got = plan(start, *a, pred, s);
        const PlanResult want = brute_force(start, *b, pred, s);
        INFO("trial " << trial << " objective " << a->name() << " bb " << bb);
        REQUIRE(got.objective_value == want.objective_value);
        REQUIRE(got.controls.size() == want.controls.size());
        for (std::size_t k = 0; k < got.controls.size(); ++k) {
          REQUIRE(got.controls[k].speed_mps == want.controls[k].speed_mps);
          REQUIRE(got.controls[k].turn_rad == want.controls[k].turn_rad);
        }
        fractional += got.predicted_connectivity > 0.0 && got.predicted_connectivity < 1.0;
      }
    }
  }
  REQUIRE(fractional > 10);  // the instances exercise fractional probabilities
}

TEST_CASE("branch and bound prunes without changing the plan", "[planning]") {
  Rng rng(5);
  PlannerSettings s;
  s.range_m = 1000.0;
  const auto pred = random_prediction(rng, 4, 3, 800.0);
  MultiHopObjective a(MultiHopTerminal::kMidpoint), b(MultiHopTerminal::kMidpoint);
  s.branch_and_bound = false;
  const PlanResult full = plan({}, a, pred, s);
  s.branch_and_bound = true;
  const PlanResult pruned = plan({}, b, pred, s);
  REQUIRE(full.nodes_expanded == 9 + 81 + 729 + 6561);
  REQUIRE(pruned.objective_value == full.objective_value);
  REQUIRE(pruned.nodes_expanded < full.nodes_expanded);  // it does prune here
  REQUIRE(pruned.stage_values == full.stage_values);
  REQUIRE(full.predicted_connectivity == full.stage_values.front());
}

TEST_CASE("every planned move respects the control set", "[planning]") {
  Rng rng(8);
  PlannerSettings s;
  s.range_m = 1500.0;
  const auto pred = random_prediction(rng, 4, 3, 1000.0);
  mobility::RelayState start;
  start.position_m = Vec2(10, -20);
  start.heading_rad = 0.3;
  SingleHopObjective obj;
  const PlanResult r = plan(start, obj, pred, s);
  REQUIRE(r.waypoints.size() == 4);
  mobility::RelayState prev = start;
  for (const auto& w : r.waypoints) {
    const double step = (w.position_m - prev.position_m).norm();
    const double turn = mobility::wrap_angle(w.heading_rad - prev.heading_rad);
    bool speed_ok = false, turn_ok = false;
    for (double v : s.controls.speeds_mps) speed_ok = speed_ok || std::abs(step - v * s.step_s) < 1e-9;
    for (double t : s.controls.turns_rad) turn_ok = turn_ok || std::abs(turn - t) < 1e-12;
    REQUIRE(speed_ok);
    REQUIRE(turn_ok);
    prev = w;
  }
}

TEST_CASE("hybrid switches to midpoint exactly when single-hop has zero probability", "[planning][hybrid]") {
  PlannerSettings s;
  s.range_m = 1000.0;
  HorizonPrediction near;
  near.centers_m = {{Vec2(300, 0), Vec2(-300, 0), Vec2(0, 300)}};
  near.radii_m = {{100, 100, 100}};
  bool single = false;
  const PlanResult a = plan_hybrid({}, near, s, single);
  REQUIRE(single);
  SingleHopObjective sh;
  REQUIRE(a.objective_value == plan({}, sh, near, s).objective_value);
  // Trackers 2 and 3 are 2600 m apart: no point is within 1000 m of both, so the
  // single-hop optimum has zero probability; a relay near (-850, 0) bridges 1-3.
  HorizonPrediction far;
  far.centers_m = {{Vec2(0, 0), Vec2(900, 0), Vec2(-1700, 0)}};
  far.radii_m = {{100, 100, 100}};
  mobility::RelayState start;
  start.position_m = Vec2(-800, 0);
  start.heading_rad = 3.14159;
  const PlanResult b = plan_hybrid(start, far, s, single);
  REQUIRE_FALSE(single);
  MultiHopObjective mid(MultiHopTerminal::kMidpoint);
  REQUIRE(b.objective_value == plan(start, mid, far, s).objective_value);
  REQUIRE(b.predicted_connectivity > 0.5);
}

TEST_CASE("multi-hop stage equals the connectivity probability of the full graph", "[planning]") {
  HorizonPrediction p;
  p.centers_m = {{Vec2(0, 0), Vec2(900, 0), Vec2(2000, 0)}};
  p.radii_m = {{50, 50, 50}};
  MultiHopObjective obj(MultiHopTerminal::kNearestPoint);
  obj.prepare(p, 1000.0);
  REQUIRE(obj.s1() == 2);  // nearest-neighbour distances 900, 900, 1100
  // Relay at (1450, 0) links trackers 2 and 3 for sure; 1-2 are 900 m apart.
  REQUIRE(obj.stage(1, Vec2(1450, 0)) == Approx(1.0));
  REQUIRE(obj.stage(1, Vec2(0, 5000)) == 0.0);
  // Somewhere in between the value is the exact probability of eq. 28.
  const Vec2 q(1020, 0);  // 980 m from tracker 3: a fractional relay link
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(4, 4);
  m(1, 2) = m(2, 1) = geometry::tracker_link_probability(1000, p.centers_m[0][0], 50, p.centers_m[0][1], 50);
  m(2, 3) = m(3, 2) = geometry::tracker_link_probability(1000, p.centers_m[0][1], 50, p.centers_m[0][2], 50);
  m(1, 3) = m(3, 1) = geometry::tracker_link_probability(1000, p.centers_m[0][0], 50, p.centers_m[0][2], 50);
  for (int i = 0; i < 3; ++i)
    m(0, i + 1) = m(i + 1, 0) = geometry::relay_link_probability(1000, 50, (q - p.centers_m[0][static_cast<std::size_t>(i)]).norm());
  REQUIRE(obj.stage(1, q) == network::connectivity_probability(m));
  REQUIRE(obj.stage(1, q) > 0.0);
  REQUIRE(obj.stage(1, q) < 1.0);
  REQUIRE(center_of_mass(p.centers_m[0]).isApprox(Vec2(2900.0 / 3, 0)));
}
