#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/geometry/link_probability.hpp"
#include "uavrelay/network/connectivity.hpp"
#include "uavrelay/network/disk_graph.hpp"
#include "uavrelay/planning/planner.hpp"
#include "prediction.hpp"

using namespace uavrelay;
using namespace uavrelay::planning;

namespace {
using uavrelay::test::random_prediction;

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
  if (which == 2) return std::make_unique<MultiHopObjective>(MultiHopTerminal::kMidpoint, 1e-6);
  return std::make_unique<BridgeObjective>(1e-6);
}
constexpr int kObjectives = 4;

// Smallest range at which the points' disk graph is connected (brute force over the
// pairwise distances).
double connecting_range(const std::vector<Vec2>& c) {
  std::vector<double> d;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j) d.push_back((c[i] - c[j]).norm());
  std::sort(d.begin(), d.end());
  for (double r : d)  // a hair above r: the disk graph compares squared distances
    if (network::disk_graph_connected(c, r * (1.0 + 1e-12))) return r;
  return 0.0;
}

// The planner's result equals brute force for objective `which`: value, controls and
// waypoints bit for bit. Returns the plan.
PlanResult require_brute_force_plan(const mobility::RelayState& start, int which, const HorizonPrediction& pred,
                                    const PlannerSettings& s) {
  auto a = make(which);
  auto b = make(which);
  const PlanResult got = plan(start, *a, pred, s);
  const PlanResult want = brute_force(start, *b, pred, s);
  INFO("objective " << a->name() << " bb " << s.branch_and_bound);
  REQUIRE(got.objective_value == want.objective_value);
  REQUIRE(got.controls.size() == want.controls.size());
  for (std::size_t k = 0; k < got.controls.size(); ++k) {
    REQUIRE(got.controls[k].speed_mps == want.controls[k].speed_mps);
    REQUIRE(got.controls[k].turn_rad == want.controls[k].turn_rad);
    REQUIRE(got.waypoints[k].position_m == want.waypoints[k].position_m);
  }
  return got;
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
    for (int which = 0; which < kObjectives; ++which) {
      for (bool bb : {false, true}) {
        s.branch_and_bound = bb;
        INFO("trial " << trial);
        const PlanResult got = require_brute_force_plan(start, which, pred, s);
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
  const PlanResult a = plan_hybrid({}, near, s);
  REQUIRE(a.single_hop);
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
  const PlanResult b = plan_hybrid(start, far, s);
  REQUIRE_FALSE(b.single_hop);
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

TEST_CASE("planner matches brute force where every link is certain (0/1 fast path)", "[planning][property]") {
  // Range 20 km, radii of tens of metres, trackers tens of km apart: links are 0 or 1
  // almost everywhere, so stage() takes the bit-mask path; it must agree exactly.
  Rng rng(77);
  PlannerSettings s;
  s.range_m = 20000.0;
  int certain_graphs = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int F = 1 + trial % 3;
    const int n = 2 + trial % 4;
    auto pred = random_prediction(rng, F, n, 25000.0);
    for (auto& r : pred.radii_m)
      for (double& x : r) x *= 0.1;
    mobility::RelayState start;
    start.position_m = Vec2(rng.uniform(-5000, 5000), rng.uniform(-5000, 5000));
    start.heading_rad = rng.uniform(-3, 3);
    for (int which = 0; which < kObjectives; ++which) {
      INFO("trial " << trial);
      (void)require_brute_force_plan(start, which, pred, s);
    }
    // The multi-hop stage equals eq. 28 on the full matrix at random relay positions.
    MultiHopObjective obj(MultiHopTerminal::kNearestPoint);
    obj.prepare(pred, s.range_m);
    for (int q = 0; q < 20; ++q) {
      const Vec2 relay(rng.uniform(-30000, 30000), rng.uniform(-30000, 30000));
      const auto& c = pred.centers_m[0];
      const auto N = static_cast<Eigen::Index>(c.size());
      Eigen::MatrixXd m = Eigen::MatrixXd::Zero(N + 1, N + 1);
      bool binary = true;
      for (Eigen::Index i = 0; i < N; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        m(0, i + 1) = m(i + 1, 0) = geometry::relay_link_probability(s.range_m, pred.radii_m[0][ui], (relay - c[ui]).norm());
        for (Eigen::Index j = i + 1; j < N; ++j) {
          const auto uj = static_cast<std::size_t>(j);
          m(i + 1, j + 1) = m(j + 1, i + 1) =
              geometry::tracker_link_probability(s.range_m, c[ui], pred.radii_m[0][ui], c[uj], pred.radii_m[0][uj]);
        }
      }
      for (Eigen::Index i = 0; i <= N; ++i)
        for (Eigen::Index j = 0; j <= N; ++j) binary = binary && (i == j || m(i, j) == 0.0 || m(i, j) == 1.0);
      certain_graphs += binary;
      REQUIRE(obj.stage(1, relay) == network::connectivity_probability(m));
    }
  }
  REQUIRE(certain_graphs > 100);  // the fast path was exercised
}

TEST_CASE("terminal bounds hold over the reachable disk", "[planning][property]") {
  Rng rng(12);
  for (int trial = 0; trial < 40; ++trial) {
    const auto pred = random_prediction(rng, 2, 2 + trial % 4, 3000.0);
    for (int which = 0; which < kObjectives; ++which) {
      auto obj = make(which);
      obj->prepare(pred, 1500.0);
      for (int q = 0; q < 50; ++q) {
        const Vec2 p(rng.uniform(-4000, 4000), rng.uniform(-4000, 4000));
        const double reach = rng.uniform(0, 500);
        const double a = rng.uniform(-3.2, 3.2), d = reach * std::sqrt(rng.uniform01());
        const Vec2 inside = p + d * Vec2(std::cos(a), std::sin(a));
        REQUIRE(obj->terminal(inside) <= obj->terminal_bound(p, reach) + 1e-18);
        REQUIRE(obj->terminal_bound(p, 0.0) == Approx(obj->terminal(p)).margin(1e-15));
      }
    }
  }
}

TEST_CASE("weakest cut: components when split, else the two sides of the bottleneck link", "[planning][property]") {
  Rng rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 6;
    std::vector<Vec2> c;
    for (int i = 0; i < n; ++i) c.emplace_back(rng.uniform(-1000, 1000), rng.uniform(-1000, 1000));
    const double range = rng.uniform(100, 1500);
    const auto g = weakest_cut_groups(c, range);
    REQUIRE(g.size() == c.size());
    if (!network::disk_graph_connected(c, range)) {
      REQUIRE(g == network::disk_graph_components(c, range));
      continue;
    }
    // Two non-empty sides, and the closest cross pair is the bottleneck: the smallest
    // range that connects all points.
    double cross = std::numeric_limits<double>::infinity();
    int ones = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      ones += g[i];
      for (std::size_t j = 0; j < c.size(); ++j)
        if (g[i] != g[j]) cross = std::min(cross, (c[i] - c[j]).norm());
    }
    REQUIRE(ones > 0);
    REQUIRE(ones < n);
    REQUIRE(cross == Approx(connecting_range(c)).epsilon(1e-12));
  }
}

TEST_CASE("bridge without look-ahead equals nearest point for three trackers", "[planning]") {
  Rng rng(21);
  PlannerSettings s;
  s.range_m = 1200.0;
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const auto pred = random_prediction(rng, 2, 3, 1500.0);
    const auto& last = pred.centers_m.back();
    // Same partition as the paper's S1 / S2 when the trackers are not yet split and
    // the furthest tracker is the one cut off by the longest MST edge.
    const auto groups = weakest_cut_groups(last, s.range_m);
    const std::size_t s1 = furthest_tracker(last);
    const bool trackers_connected = network::disk_graph_connected(last, s.range_m);
    int s1_alone = 0;
    for (std::size_t i = 0; i < 3; ++i) s1_alone += groups[i] == groups[s1];
    if (!trackers_connected || s1_alone != 1) continue;
    BridgeObjective bridge(1e-6);
    MultiHopObjective nearest(MultiHopTerminal::kNearestPoint, 1e-6);
    const PlanResult a = plan({}, bridge, pred, s);
    const PlanResult b = plan({}, nearest, pred, s);
    REQUIRE(a.objective_value == Approx(b.objective_value).epsilon(1e-14));
    ++compared;
  }
  REQUIRE(compared > 5);
}

TEST_CASE("greedy-speed search: exact with one speed, labelled, never better than exact", "[planning]") {
  Rng rng(9);
  for (int trial = 0; trial < 12; ++trial) {
    const auto pred = random_prediction(rng, 1 + trial % 4, 3, 900.0);
    PlannerSettings exact;
    exact.range_m = 1000.0;
    PlannerSettings greedy = exact;
    greedy.method = SearchMethod::kGreedySpeed;
    MultiHopObjective a(MultiHopTerminal::kMidpoint), b(MultiHopTerminal::kMidpoint);
    const PlanResult g = plan({}, a, pred, greedy);
    const PlanResult e = plan({}, b, pred, exact);
    REQUIRE(g.status == PlanStatus::kGreedySpeedHeuristic);
    REQUIRE(e.status == PlanStatus::kExactSolution);
    REQUIRE(g.objective_value <= e.objective_value);
    REQUIRE(g.nodes_expanded == [&] {  // 3^F heading sequences x 3 speeds x F steps
      long seq = 1;
      for (int k = 0; k < pred.steps(); ++k) seq *= 3;
      return seq * 3 * pred.steps();
    }());
    greedy.controls.speeds_mps = {30.0};
    exact.controls.speeds_mps = {30.0};
    const PlanResult g1 = plan({}, a, pred, greedy), e1 = plan({}, b, pred, exact);
    REQUIRE(g1.objective_value == Approx(e1.objective_value).epsilon(1e-14));  // summed in another order
    for (std::size_t k = 0; k < g1.controls.size(); ++k) REQUIRE(g1.controls[k].turn_rad == e1.controls[k].turn_rad);
  }
}

TEST_CASE("min-aggregated single-hop is the weakest link", "[planning]") {
  HorizonPrediction p;
  p.centers_m = {{Vec2(0, 0), Vec2(1870, 0)}};
  p.radii_m = {{100, 100}};
  SingleHopObjective prod(kDefaultEpsilonPerM, SingleHopAggregation::kProduct);
  SingleHopObjective mn(kDefaultEpsilonPerM, SingleHopAggregation::kMin);
  prod.prepare(p, 1000.0);
  mn.prepare(p, 1000.0);
  const Vec2 q(920, 0);  // 920 m and 950 m away: both links fractional
  const double r1 = geometry::relay_link_probability(1000.0, 100, 920.0);
  const double r2 = geometry::relay_link_probability(1000.0, 100, 950.0);
  REQUIRE(r2 < r1);
  REQUIRE(r1 < 1.0);
  REQUIRE(prod.stage(1, q) == r1 * r2);
  REQUIRE(mn.stage(1, q) == r2);
  REQUIRE(prod.stage(1, q) < mn.stage(1, q));
}

namespace {
// J of a control sequence flown from `start`, recomputed from its controls.
double value_of(const mobility::RelayState& start, Objective& obj, const HorizonPrediction& pred, const PlannerSettings& s,
                const std::vector<mobility::RelayControl>& controls) {
  obj.prepare(pred, s.range_m);
  mobility::RelayState x = start;
  double j = 0.0;
  for (std::size_t k = 0; k < controls.size(); ++k) {
    x = mobility::step_relay(x, controls[k], s.step_s);
    j += obj.stage(static_cast<int>(k) + 1, x.position_m);
  }
  return j + obj.terminal(x.position_m);
}
}  // namespace

TEST_CASE("a stop rule ends the search with the best complete plan so far, better with more budget", "[planning][deadline]") {
  Rng rng(77);
  long pruned_stops = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const auto pred = random_prediction(rng, 4, 3, 900.0);
    mobility::RelayState start;
    start.heading_rad = rng.uniform(-3, 3);
    for (int which = 0; which < kObjectives; ++which) {
      for (bool bb : {false, true}) {
        INFO("trial " << trial << " objective " << which << " bb " << bb);
        PlannerSettings s;
        s.range_m = 1000.0;
        s.branch_and_bound = bb;
        auto o = make(which);
        const PlanResult exact = plan(start, *o, pred, s);
        REQUIRE(exact.status == PlanStatus::kExactSolution);
        // A rule that never fires changes nothing but the count of the first dive.
        s.stop = [](long) { return false; };
        const PlanResult unstopped = plan(start, *o, pred, s);
        REQUIRE(unstopped.status == PlanStatus::kExactSolution);
        REQUIRE(unstopped.objective_value == exact.objective_value);
        REQUIRE(unstopped.stage_values == exact.stage_values);
        double previous = -std::numeric_limits<double>::infinity();
        long stops = 0;
        for (long budget : {0L, 300L, 700L, 1500L, 3000L, 6000L, 100000L}) {
          INFO("budget " << budget);
          long asked = 0;
          s.stop = [&](long n) {
            ++asked;
            REQUIRE(n % kStopCheckNodes == 0);
            return n >= budget;
          };
          const PlanResult r = plan(start, *o, pred, s);
          REQUIRE(r.controls.size() == 4);  // always a complete plan
          REQUIRE(r.waypoints.size() == 4);
          // Its value is the value of its own controls, never above the optimum, and
          // more budget never gives a worse plan (the search order is fixed).
          REQUIRE(r.objective_value == Approx(value_of(start, *make(which), pred, s, r.controls)).margin(1e-12));
          REQUIRE(r.objective_value <= exact.objective_value);
          REQUIRE(r.objective_value >= previous);
          previous = r.objective_value;
          if (r.status == PlanStatus::kStoppedBestSoFar) {
            ++stops;
            REQUIRE(r.nodes_expanded >= budget);  // stopped at the first check past the budget
            REQUIRE(r.nodes_expanded < std::max(budget, 4L * 9) + kStopCheckNodes);  // the dive: F x |U|
          } else {
            REQUIRE(r.objective_value == exact.objective_value);
            REQUIRE(r.stage_values == exact.stage_values);
          }
          REQUIRE(asked == r.nodes_expanded / kStopCheckNodes);
        }
        REQUIRE(previous == exact.objective_value);  // the largest budget finishes
        if (!bb) REQUIRE(stops >= 1);  // the full tree (7380 nodes) is cut by the small budgets
        pruned_stops += bb ? stops : 0;
      }
    }
  }
  REQUIRE(pruned_stops > 0);  // and so are some pruned searches
}

TEST_CASE("a stop rule ends the greedy search after whole sequences, and hybrid's two searches", "[planning][deadline]") {
  Rng rng(78);
  const auto pred = random_prediction(rng, 3, 3, 900.0);
  PlannerSettings s;
  s.range_m = 1000.0;
  s.method = SearchMethod::kGreedySpeed;
  MultiHopObjective a(MultiHopTerminal::kMidpoint);
  const PlanResult full = plan({}, a, pred, s);
  s.stop = [](long) { return true; };
  const PlanResult first = plan({}, a, pred, s);
  REQUIRE(first.status == PlanStatus::kStoppedBestSoFar);
  REQUIRE(first.nodes_expanded == 3 * 3);  // one heading sequence: 3 speeds x F steps
  REQUIRE(first.controls.size() == 3);
  REQUIRE(first.objective_value <= full.objective_value);
  long calls = 0;
  s.stop = [&](long) { return ++calls > 5; };
  const PlanResult some = plan({}, a, pred, s);
  REQUIRE(some.nodes_expanded == 6 * 3 * 3);
  REQUIRE(some.objective_value >= first.objective_value);

  PlannerSettings h;
  h.range_m = 1000.0;
  h.branch_and_bound = false;  // 819 nodes: past the first check
  h.stop = [](long) { return true; };
  const PlanResult hy = plan_hybrid({}, pred, h);
  REQUIRE(hy.status == PlanStatus::kStoppedBestSoFar);
  REQUIRE(hy.controls.size() == 3);
}

// The authors' code (their costFunction3_0 / 3_5, the `paper` preset's greedy search):
// the multi-hop distance term at every horizon step, with that step's S1 and S2.
TEST_CASE("multi-hop every-step terms: each step's distance term with that step's S1, as the authors' cost functions", "[planning][paper]") {
  HorizonPrediction p;
  // Step 1: tracker 3 is alone (nearest-neighbour distances 900, 900, 1100); step 2:
  // tracker 1 is (tracker 1 moved away to the west).
  p.centers_m = {{Vec2(0, 0), Vec2(900, 0), Vec2(2000, 0)}, {Vec2(-3000, 0), Vec2(900, 0), Vec2(2000, 0)}};
  p.radii_m = {{50, 50, 50}, {50, 50, 50}};
  const Vec2 q(1000, 400);
  const double eps = 1e-12;
  const auto d = [&](const Vec2& c) { return (q - c).norm(); };
  MultiHopObjective near(MultiHopTerminal::kNearestPoint, eps, true), mid(MultiHopTerminal::kMidpoint, eps, true);
  MultiHopObjective text(MultiHopTerminal::kNearestPoint, eps, false);
  for (auto* o : {&near, &mid, &text}) o->prepare(p, 1000.0);
  REQUIRE(near.s1(1) == 2);
  REQUIRE(near.s1(2) == 0);
  // Nearest point: -eps max(d_S1, d of the S2 tracker nearest the relay), per step.
  CHECK(near.greedy_step_term(1, 2, q) == Approx(-eps * std::max(d(Vec2(2000, 0)), std::min(d(Vec2(0, 0)), d(Vec2(900, 0))))));
  CHECK(near.greedy_step_term(2, 2, q) == Approx(-eps * std::max(d(Vec2(-3000, 0)), std::min(d(Vec2(900, 0)), d(Vec2(2000, 0))))));
  // Midpoint: -eps max(d_S1, d of S2's centroid), per step.
  CHECK(mid.greedy_step_term(1, 2, q) == Approx(-eps * std::max(d(Vec2(2000, 0)), d(Vec2(450, 0)))));
  CHECK(mid.greedy_step_term(2, 2, q) == Approx(-eps * std::max(d(Vec2(-3000, 0)), d(Vec2(1450, 0)))));
  // The last step's is the text's Mayer term; without the flag only the last step has one.
  CHECK(near.greedy_step_term(2, 2, q) == near.terminal(q));
  CHECK(text.greedy_step_term(1, 2, q) == 0.0);
  CHECK(text.greedy_step_term(2, 2, q) == text.terminal(q));
}

// Their costFunction2: min rho_i - eps max_i d_i at every step, d_i to that step's
// positions (scripts/authors-octave flew it against their code in Octave: the same
// relay trajectory on scenario 15 at F = 1 and 4).
TEST_CASE("single-hop every-step term: min aggregation takes each step's own farthest tracker, as the authors' costFunction2", "[planning][paper]") {
  HorizonPrediction p;
  p.centers_m = {{Vec2(0, 0), Vec2(900, 0)}, {Vec2(-3000, 0), Vec2(900, 0)}};
  p.radii_m = {{50, 50}, {50, 50}};
  const Vec2 q(1000, 400);
  const double eps = 1e-12;
  const auto d = [&](const Vec2& c) { return (q - c).norm(); };
  SingleHopObjective authors(eps, SingleHopAggregation::kMin), text(eps, SingleHopAggregation::kProduct);
  authors.prepare(p, 5000.0);
  text.prepare(p, 5000.0);
  CHECK(authors.greedy_step_term(1, 2, q) == Approx(-eps * d(Vec2(0, 0))));      // step 1: tracker 1 at the origin is farthest
  CHECK(authors.greedy_step_term(2, 2, q) == Approx(-eps * d(Vec2(-3000, 0))));  // step 2: tracker 1 moved west
  CHECK(authors.greedy_step_term(1, 2, q) != authors.greedy_step_term(2, 2, q));
  CHECK(authors.greedy_step_term(2, 2, q) == authors.terminal(q));  // the last step's is the Mayer term
  CHECK(text.greedy_step_term(1, 2, q) == 0.0);                     // the text: the Mayer term only
  CHECK(text.greedy_step_term(2, 2, q) == text.terminal(q));
}

TEST_CASE("the authors' hybrid values each candidate by single-hop unless that is negative, then by midpoint", "[planning][paper]") {
  HorizonPrediction p;
  p.centers_m = {{Vec2(0, 0), Vec2(800, 0), Vec2(1600, 0)}};  // tracker links certain: 800 + 2 x 100 <= R
  p.radii_m = {{100, 100, 100}};
  const double R = 1000.0, eps = 1e-12;
  StepwiseHybridObjective h(eps);
  h.prepare(p, R);
  SingleHopObjective single(eps, SingleHopAggregation::kMin);
  single.prepare(p, R);
  MultiHopObjective mid(MultiHopTerminal::kMidpoint, eps, true);
  mid.prepare(p, R);
  // At (850, 0) every tracker is within R - r (850, 50, 750 m): single-hop's value, min rho = 1, is used.
  const Vec2 star(850, 0);
  REQUIRE(single.stage(1, star) == 1.0);
  REQUIRE(h.single_hop_at(1, star));
  CHECK(h.stage(1, star) == 1.0);
  CHECK(h.greedy_step_term(1, 1, star) == single.terminal(star));
  // At (-500, 0) tracker 3 is 2100 m away (rho 0): single-hop's value is negative, so
  // the candidate is valued by midpoint (tracker 1 linked, 2 through 1, 3 through 2: the
  // graph is connected with probability 1).
  const Vec2 west(-500, 0);
  REQUIRE(single.stage(1, west) == 0.0);
  REQUIRE_FALSE(h.single_hop_at(1, west));
  CHECK(h.stage(1, west) == mid.stage(1, west));
  CHECK(mid.stage(1, west) == Approx(1.0));
  CHECK(h.greedy_step_term(1, 1, west) == mid.greedy_step_term(1, 1, west));
  // The greedy search with it (the paper preset's hybrid) reports which rule its first step used.
  PlannerSettings s;
  s.range_m = R;
  s.method = SearchMethod::kGreedySpeed;
  s.single_hop_aggregation = SingleHopAggregation::kMin;
  mobility::RelayState start;
  start.position_m = Vec2(850, 0);
  const PlanResult r = plan_hybrid(start, p, s);
  REQUIRE(r.status == PlanStatus::kGreedySpeedHeuristic);
  CHECK(r.single_hop == h.single_hop_at(1, r.waypoints.front().position_m));
  CHECK(r.objective_value == plan_greedy_speed(start, h, p, s).objective_value);
}
