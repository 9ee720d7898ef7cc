#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/disk_graph.hpp"

using namespace uavrelay::network;

namespace {
// Brute force: is any point of a square grid of spacing h a feasible relay position?
bool grid_feasible(const std::vector<Vec2>& trk, double R, double h, bool multi_hop) {
  Vec2 lo = trk[0], hi = trk[0];
  for (const Vec2& p : trk) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= R;
  hi.array() += R;
  std::vector<Vec2> with_relay = trk;
  with_relay.push_back(Vec2::Zero());
  for (double x = lo.x(); x <= hi.x(); x += h) {
    for (double y = lo.y(); y <= hi.y(); y += h) {
      const Vec2 q(x, y);
      if (multi_hop) {
        with_relay.back() = q;
        if (disk_graph_connected(with_relay, R)) return true;
      } else if (star_connected(q, trk, R)) {
        return true;
      }
    }
  }
  return false;
}
}  // namespace

TEST_CASE("feasibility equals a brute-force grid search on robust random instances, N = 2..8",
          "[network][bounds][property]") {
  uavrelay::Rng rng(8);
  const double R = 1.0, margin = 0.05;  // robust: same verdict at R(1 - margin) and R(1 + margin)
  const double h = 0.7 * margin * R;    // any feasible disk of radius margin*R holds a grid point
  int checked_single = 0, checked_multi = 0, feasible_seen = 0, infeasible_seen = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto n = static_cast<std::size_t>(2 + trial % 7);
    std::vector<Vec2> trk;
    const double spread = rng.uniform(1.0, 4.0);
    for (std::size_t i = 0; i < n; ++i) trk.emplace_back(rng.uniform(0, spread), rng.uniform(0, spread));
    for (bool multi : {false, true}) {
      const auto exact = [&](double r) { return multi ? multi_hop_feasible(trk, r) : single_hop_feasible(trk, r); };
      const bool inner = exact(R * (1 - margin)), outer = exact(R * (1 + margin));
      if (inner != outer) continue;  // too close to the boundary for a grid to decide
      INFO("trial " << trial << " n=" << n << " multi=" << multi);
      REQUIRE(exact(R) == inner);
      REQUIRE(grid_feasible(trk, R, h, multi) == inner);
      (multi ? checked_multi : checked_single)++;
      (inner ? feasible_seen : infeasible_seen)++;
    }
  }
  // The sample must exercise both verdicts and both objectives.
  REQUIRE(checked_single > 100);
  REQUIRE(checked_multi > 100);
  REQUIRE(feasible_seen > 50);
  REQUIRE(infeasible_seen > 50);
}

TEST_CASE("witness points really connect the network", "[network][bounds]") {
  uavrelay::Rng rng(81);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec2> trk;
    const auto n = static_cast<std::size_t>(2 + trial % 7);
    for (std::size_t i = 0; i < n; ++i) trk.emplace_back(rng.uniform(0, 3), rng.uniform(0, 3));
    Vec2 q;
    const double tol = 1.0 + 1e-8;
    if (find_single_hop_point(trk, 1.0, q)) REQUIRE(star_connected(q, trk, tol));
    if (find_multi_hop_point(trk, 1.0, q)) {
      trk.push_back(q);
      REQUIRE(disk_graph_connected(trk, tol));
    }
  }
}

TEST_CASE("the paper's three-tracker cases (Section VI)", "[network][bounds]") {
  const double R = 1.0;
  // All three communicate: feasible for both.
  std::vector<Vec2> a{Vec2(0, 0), Vec2(0.5, 0), Vec2(0.25, 0.3)};
  REQUIRE(single_hop_feasible(a, R));
  REQUIRE(multi_hop_feasible(a, R));
  // Two communicate, third within 2R of the pair: multi-hop only.
  std::vector<Vec2> b{Vec2(0, 0), Vec2(0.9, 0), Vec2(-1.9, 0)};
  REQUIRE_FALSE(single_hop_feasible(b, R));
  REQUIRE(multi_hop_feasible(b, R));
  // Third beyond 2R of both: infeasible.
  std::vector<Vec2> c{Vec2(0, 0), Vec2(0.9, 0), Vec2(-2.1, 0)};
  REQUIRE_FALSE(multi_hop_feasible(c, R));
  // None communicate, all pairwise in (R, 2R): equilateral triangle of side s is
  // single-hop feasible iff its circumradius s/sqrt(3) <= R.
  const double s_ok = 1.7, s_bad = 1.8;
  for (double s : {s_ok, s_bad}) {
    std::vector<Vec2> t{Vec2(0, 0), Vec2(s, 0), Vec2(s / 2, s * std::sqrt(3.0) / 2)};
    REQUIRE(single_hop_feasible(t, R) == (s / std::sqrt(3.0) <= R));
    REQUIRE(multi_hop_feasible(t, R) == (s / std::sqrt(3.0) <= R));
  }
  // Tangent disks: exactly 2R apart is feasible (the midpoint).
  std::vector<Vec2> tangent{Vec2(0, 0), Vec2(2, 0)};
  REQUIRE(single_hop_feasible(tangent, R));
}

TEST_CASE("lifetime bound counts feasible steps", "[network][bounds]") {
  std::vector<std::vector<Vec2>> traj;
  for (int k = 0; k < 10; ++k) traj.push_back({Vec2(0, 0), Vec2(0.5 * k, 0)});
  const LifetimeBound b = lifetime_bound(traj, 1.0);
  REQUIRE(b.steps == 10);
  REQUIRE(b.single_hop_feasible_steps == 5);  // 0.5 k <= 2 -> k = 0..4
  REQUIRE(b.multi_hop_feasible_steps == 5);
}
