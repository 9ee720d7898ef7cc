// The algorithm registry (one file per algorithm) and the regain planner.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <set>
#include <string>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/planning/algorithms.hpp"

using namespace uavrelay;
using namespace uavrelay::planning;
namespace fs = std::filesystem;

namespace {

PlannerSettings settings_for(double range_m) {
  PlannerSettings s;
  s.range_m = range_m;
  s.step_s = 2.0;
  return s;
}

PlanResult plan_with(std::string_view algorithm, const mobility::RelayState& start, const HorizonPrediction& p,
                     const PlannerSettings& s) {
  const AlgorithmEntry* e = find_algorithm(algorithm);
  REQUIRE(e != nullptr);
  return e->make(s)->plan(start, p, s);
}

// Three trackers flying east; tracker 3 far to the north, flying north.
HorizonPrediction three_trackers(int horizon) {
  HorizonPrediction p;
  const std::vector<Vec2> c0{{0, 0}, {8000, 0}, {4000, 30000}};
  const std::vector<Vec2> v{{30, 0}, {30, 0}, {0, 30}};
  for (int t = 1; t <= horizon; ++t) {
    std::vector<Vec2> c;
    std::vector<double> r;
    for (std::size_t i = 0; i < c0.size(); ++i) {
      c.push_back(c0[i] + 2.0 * t * v[i]);
      r.push_back(10.0 * v[i].norm());
    }
    p.centers_m.push_back(c);
    p.radii_m.push_back(r);
  }
  for (std::size_t i = 0; i < c0.size(); ++i) p.lookahead_centers_m.push_back(c0[i] + 600.0 * v[i]);
  return p;
}

void expect_same_plan(const PlanResult& a, const PlanResult& b) {
  REQUIRE(a.waypoints.size() == b.waypoints.size());
  for (std::size_t k = 0; k < a.waypoints.size(); ++k) {
    REQUIRE(a.waypoints[k].position_m == b.waypoints[k].position_m);
    REQUIRE(a.waypoints[k].heading_rad == b.waypoints[k].heading_rad);
  }
  REQUIRE(a.objective_value == b.objective_value);
}

}  // namespace

TEST_CASE("algorithms: every file of src/algorithms is registered under its own name, in table order",
          "[planning][algorithms]") {
  std::set<std::string> files;
  for (const auto& f : fs::directory_iterator(fs::path(UAVRELAY_SOURCE_DIR) / "libs/planning/src/algorithms")) {
    std::string name = f.path().stem().string();
    std::replace(name.begin(), name.end(), '_', '-');  // center_of_mass.cpp registers center-of-mass
    files.insert(name);
  }
  std::set<std::string> registered;
  int last_order = -1;
  for (const auto& e : algorithms()) {
    INFO(e.info.name);
    registered.emplace(e.info.name);
    REQUIRE(e.info.order >= last_order);
    last_order = e.info.order;
    REQUIRE_FALSE(e.info.summary.empty());
    REQUIRE(static_cast<bool>(e.make) == !e.info.centroid);
    REQUIRE(find_algorithm(e.info.name) == &e);
  }
  REQUIRE(registered == files);
  REQUIRE(find_algorithm("no-such-planner") == nullptr);
  // The paper's five come first, in the paper's order, then ours.
  std::vector<std::string> names;
  for (const auto& e : algorithms()) names.emplace_back(e.info.name);
  REQUIRE(names == std::vector<std::string>{"center-of-mass", "single-hop", "nearest-point", "midpoint", "hybrid",
                                            "bridge", "regain"});
  for (const auto& e : algorithms()) {
    const bool paper = e.info.name != "bridge" && e.info.name != "regain";
    REQUIRE(e.info.paper == paper);
  }
}

TEST_CASE("algorithms: the registered planners plan as the objectives they wrap", "[planning][algorithms]") {
  const PlannerSettings s = settings_for(20000.0);
  const mobility::RelayState start{{4000, 3000}, 0.5, 30.0};
  const HorizonPrediction p = three_trackers(2);
  BridgeObjective bridge;
  expect_same_plan(plan_with("bridge", start, p, s), plan(start, bridge, p, s));
  MultiHopObjective nearest(MultiHopTerminal::kNearestPoint);
  expect_same_plan(plan_with("nearest-point", start, p, s), plan(start, nearest, p, s));
  SingleHopObjective single;
  const PlanResult sh = plan_with("single-hop", start, p, s);
  expect_same_plan(sh, plan(start, single, p, s));
  REQUIRE(sh.single_hop);
  REQUIRE_FALSE(plan_with("midpoint", start, p, s).single_hop);
}

TEST_CASE("regain: the largest sigma of a 2-D covariance is the square root of its largest eigenvalue",
          "[planning][algorithms][regain]") {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix2d a;
    a << rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-100, 100);
    const Eigen::Matrix2d c = a * a.transpose();
    const double want = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(c).eigenvalues().maxCoeff());
    REQUIRE(largest_sigma_m(c) == Approx(want).epsilon(1e-9));
  }
  REQUIRE(largest_sigma_m(Eigen::Matrix2d::Zero()) == 0.0);
}

TEST_CASE("regain: without covariance, or with every tracker heard and certain, it is bridge",
          "[planning][algorithms][regain]") {
  const PlannerSettings s = settings_for(20000.0);
  const mobility::RelayState start{{4000, 3000}, 0.5, 30.0};
  for (int horizon : {1, 3}) {
    HorizonPrediction p = three_trackers(horizon);
    expect_same_plan(plan_with("regain", start, p, s), plan_with("bridge", start, p, s));
    // Heard this step, 2 sigma below k |v| = 300 m: the paper's radius stands.
    p.sample_age_s = {0.0, 0.0, 2.0};
    p.position_sigma_m.assign(static_cast<std::size_t>(horizon), std::vector<double>{10.0, 100.0, 149.0});
    expect_same_plan(plan_with("regain", start, p, s), plan_with("bridge", start, p, s));
  }
}

TEST_CASE("regain: a lost tracker is planned with its grown disk, anchored where the filter expects it",
          "[planning][algorithms][regain]") {
  const PlannerSettings s = settings_for(20000.0);
  const mobility::RelayState start{{4000, 3000}, 0.5, 30.0};
  const int horizon = 2;
  HorizonPrediction p = three_trackers(horizon);
  // Tracker 3 unheard for 120 s: 4 km sigma, growing.
  p.sample_age_s = {0.0, 0.0, 120.0};
  p.position_sigma_m = {{5.0, 5.0, 4000.0}, {5.0, 5.0, 4100.0}};
  // The documented model, built by hand: bridge on radii max(k |v|, 2 sigma), the lost
  // tracker's look-ahead centre replaced by its horizon-end prediction.
  HorizonPrediction by_hand = p;
  for (std::size_t t = 0; t < 2; ++t) {
    for (std::size_t i = 0; i < 3; ++i) {
      by_hand.radii_m[t][i] = std::max(p.radii_m[t][i], 2.0 * p.position_sigma_m[t][i]);
    }
  }
  by_hand.lookahead_centers_m[2] = p.centers_m.back()[2];
  by_hand.position_sigma_m.clear();
  by_hand.sample_age_s.clear();
  const PlanResult regain = plan_with("regain", start, p, s);
  expect_same_plan(regain, plan_with("bridge", start, by_hand, s));
  // And it differs from bridge: the grown disk reaches where the estimate alone does
  // not. The relay is 27 km from tracker 3's centre (R = 20 km): with the 300 m disk
  // of k |v| no first move can reach it, with the 8 km disk of 2 sigma one can.
  const PlanResult bridge = plan_with("bridge", start, p, s);
  REQUIRE(bridge.predicted_connectivity == 0.0);
  REQUIRE(regain.predicted_connectivity > 0.0);
}

TEST_CASE("regain: a bad covariance table is refused", "[planning][algorithms][regain]") {
  const PlannerSettings s = settings_for(20000.0);
  const mobility::RelayState start{{0, 0}, 0.0, 30.0};
  HorizonPrediction p = three_trackers(2);
  p.position_sigma_m = {{1.0, 1.0, 1.0}};  // one step of two
  REQUIRE_THROWS_AS(plan_with("regain", start, p, s), std::invalid_argument);
  p.position_sigma_m = {{1.0, 1.0, 1.0}, {1.0, -1.0, 1.0}};
  REQUIRE_THROWS_AS(plan_with("regain", start, p, s), std::invalid_argument);
  p.position_sigma_m.clear();
  p.sample_age_s = {0.0, 1.0};  // two trackers of three
  REQUIRE_THROWS_AS(plan_with("regain", start, p, s), std::invalid_argument);
}
