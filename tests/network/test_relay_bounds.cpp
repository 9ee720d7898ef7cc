// The K-relay Section VI bound (network/relay_bounds.hpp) against closed forms and
// brute force over a grid of relay positions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>

#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/disk_graph.hpp"
#include "uavrelay/network/relay_bounds.hpp"

using namespace uavrelay::network;

namespace {
// Whether trackers plus relays form one connected disk graph (the definition).
bool joint_connected(const std::vector<Vec2>& trackers, const std::vector<Vec2>& relays, double range_m) {
  std::vector<Vec2> all = trackers;
  all.insert(all.end(), relays.begin(), relays.end());
  const auto label = disk_graph_components(all, range_m * (1.0 + 1e-7));
  return std::all_of(label.begin(), label.end(), [&](int l) { return l == label.front(); });
}

// Which components of the trackers' own graph each grid point reaches (a mask), and
// the mask of all of them.
std::pair<std::vector<unsigned>, unsigned> touches(const std::vector<Vec2>& trackers, const std::vector<Vec2>& grid,
                                                   double range_m) {
  const auto label = disk_graph_components(trackers, range_m);
  const int components = *std::max_element(label.begin(), label.end()) + 1;
  std::vector<unsigned> touch(grid.size(), 0);
  for (std::size_t a = 0; a < grid.size(); ++a) {
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      touch[a] |= (grid[a] - trackers[i]).norm() <= range_m ? 1U << label[i] : 0U;
    }
  }
  return {touch, (1U << components) - 1};
}
}  // namespace

TEST_CASE("two relays: two trackers are connectable exactly up to 3 R apart (a chain of three links)", "[network][bounds][relays]") {
  const double R = 1000.0;
  for (const double d : {500.0, 1999.0, 2001.0, 2999.0, 3000.0, 3001.0, 5000.0}) {
    const std::vector<Vec2> t{Vec2(0, 0), Vec2(d, 0)};
    INFO("d = " << d);
    REQUIRE(relays_feasible(t, R, 1) == (d <= 2000.0));
    REQUIRE(relays_feasible(t, R, 2) == (d <= 3000.0));
    Vec2 p, q;
    if (find_two_relay_points(t, R, p, q)) REQUIRE(joint_connected(t, {p, q}, R));
  }
  // Three trackers on a line 2.5 R apart: one relay bridges no pair, two relays
  // bridge both gaps (each relay within R of both neighbours is impossible at 2.5 R,
  // but relay-relay links are: tracker - relay - relay - tracker needs 3 R).
  const std::vector<Vec2> line{Vec2(0, 0), Vec2(2500, 0), Vec2(5000, 0)};
  REQUIRE_FALSE(relays_feasible(line, R, 1));
  REQUIRE_FALSE(relays_feasible(line, R, 2));  // two gaps, each needs a relay, and a bridged gap of 2.5 R needs both
  const std::vector<Vec2> near_line{Vec2(0, 0), Vec2(1900, 0), Vec2(3800, 0)};
  REQUIRE_FALSE(relays_feasible(near_line, R, 1));
  REQUIRE(relays_feasible(near_line, R, 2));  // one relay per gap
}

TEST_CASE("two relays: exact against brute force over a grid of relay pairs, witnesses connect", "[network][bounds][relays]") {
  const double R = 1000.0;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 4500.0);
  int feasible_two = 0, feasible_one = 0, grid_found = 0;
  for (int instance = 0; instance < 60; ++instance) {
    const int n = 2 + instance % 4;  // 2..5 trackers
    std::vector<Vec2> t;
    for (int i = 0; i < n; ++i) t.emplace_back(u(rng), u(rng));
    Vec2 p, q;
    const bool exact = find_two_relay_points(t, R, p, q);
    INFO("instance " << instance);
    if (exact) REQUIRE(joint_connected(t, {p, q}, R));  // sound: the witness works
    // Complete: any grid pair that connects everything must have been found.
    std::vector<Vec2> grid;
    for (double x = -R; x <= 4500.0 + R; x += R / 8.0) {
      for (double y = -R; y <= 4500.0 + R; y += R / 8.0) grid.emplace_back(x, y);
    }
    // Every component must be touched by a relay (the definition, not the lemma the
    // search rests on): a cheap filter before the full connectivity test.
    const auto touched = touches(t, grid, R);  // (not a structured binding: clang 14 cannot capture one)
    const std::vector<unsigned>& touch = touched.first;
    const unsigned all = touched.second;
    bool brute = false;
    for (std::size_t a = 0; a < grid.size() && !brute; ++a) {
      if (touch[a] == 0) continue;  // a relay that reaches no tracker helps only beside one that does
      for (std::size_t b = a; b < grid.size() && !brute; ++b) {
        if ((touch[a] | touch[b]) == all) brute = joint_connected(t, {grid[a], grid[b]}, R);
      }
    }
    if (brute) REQUIRE(exact);
    grid_found += brute ? 1 : 0;
    feasible_two += exact ? 1 : 0;
    feasible_one += relays_feasible(t, R, 1) ? 1 : 0;
    REQUIRE(relays_feasible(t, R, 2) == exact);
    if (relays_feasible(t, R, 1)) REQUIRE(exact);      // more relays never hurt
    if (exact) REQUIRE(relays_feasible(t, R, 3));       // three relays do what two do
  }
  // The instances are a mix, and the grid (R / 8) misses few of the exact answers.
  CHECK(feasible_one < feasible_two);
  CHECK(feasible_two < 60);
  CHECK(grid_found >= feasible_two - 6);
}

TEST_CASE("three relays: closed forms for a line and an equilateral triangle, the upper bound loose on both", "[network][bounds][relays]") {
  const double R = 1000.0;
  // Three trackers on a line s apart, s > 2 R: no relay touches two of them, and a
  // path from the first to the last needs either 2 s <= 4 R (three relays in a row)
  // or a chain of two relays across each gap: four. So three never suffice, while
  // the upper bound (widest gap <= 4 R, three vertices touch three components) says
  // they might up to s = 4 R.
  for (const double s : {2001.0, 2500.0, 3999.0}) {
    const std::vector<Vec2> line{Vec2(0, 0), Vec2(s, 0), Vec2(2 * s, 0)};
    INFO("s = " << s);
    REQUIRE(relays_bound_kind(line.size(), 3) == RelayBoundKind::kExact);
    REQUIRE_FALSE(relays_feasible(line, R, 2));
    REQUIRE(relays_upper_bound(line, R, 3));
    REQUIRE_FALSE(relays_feasible(line, R, 3));
    std::array<Vec2, 3> w;
    REQUIRE_FALSE(find_three_relay_points(line, R, w));
  }
  // An equilateral triangle of side s: two relays need s <= 2 R (each then touches two
  // corners); three, as a chain whose middle relay is within R of one corner and 2 R of
  // the other two, reach s* with (s/2)^2 + (s sqrt(3)/2 - R)^2 = (2 R)^2, that is
  // s* = (sqrt 3 + sqrt 15) R / 2 = 2.8025 R (three relays in a star reach only
  // (1 + sqrt 3) R = 2.732 R).
  const double star = (std::sqrt(3.0) + std::sqrt(15.0)) * R / 2.0;
  const auto triangle = [](double s) {
    return std::vector<Vec2>{Vec2(0, 0), Vec2(s, 0), Vec2(s / 2.0, s * std::sqrt(3.0) / 2.0)};
  };
  for (const double s : {2001.0, 2750.0, star * (1.0 - 1e-6)}) {
    INFO("s = " << s);
    const auto t = triangle(s);
    REQUIRE_FALSE(relays_feasible(t, R, 2));
    std::array<Vec2, 3> w;
    REQUIRE(find_three_relay_points(t, R, w));
    REQUIRE(joint_connected(t, {w[0], w[1], w[2]}, R));
    REQUIRE(relays_feasible(t, R, 3));
  }
  for (const double s : {star * (1.0 + 1e-6), 2900.0, 3500.0}) {
    INFO("s = " << s);
    const auto t = triangle(s);
    REQUIRE(relays_upper_bound(t, R, 3));
    REQUIRE_FALSE(relays_feasible(t, R, 3));
  }
  // Beyond kExactThreeRelayMaxTrackers the answer is the upper bound, and says so.
  REQUIRE(relays_bound_kind(kExactThreeRelayMaxTrackers + 1, 3) == RelayBoundKind::kUpperBound);
  REQUIRE(relays_bound_kind(4, 4) == RelayBoundKind::kUpperBound);
  REQUIRE(relays_bound_kind(100, 2) == RelayBoundKind::kExact);
}

TEST_CASE("three relays: exact against brute force over a grid of relay triples, witnesses connect", "[network][bounds][relays]") {
  const double R = 1000.0, side = 4500.0, h = R / 4.0;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Vec2> grid;
  for (double x = -R; x <= side + R; x += h) {
    for (double y = -R; y <= side + R; y += h) grid.emplace_back(x, y);
  }
  int asked = 0, feasible = 0, grid_found = 0, loose = 0;
  for (int instance = 0; asked < 40; ++instance) {
    const int n = 3 + instance % 4;  // 3..6 trackers
    std::vector<Vec2> t;
    for (int i = 0; i < n; ++i) t.emplace_back(u(rng), u(rng));
    // Only the instances the third relay decides: two are not enough, the bound allows three.
    if (relays_feasible(t, R, 2) || !relays_upper_bound(t, R, 3)) continue;
    ++asked;
    INFO("instance " << instance);
    std::array<Vec2, 3> w;
    const bool exact = find_three_relay_points(t, R, w);
    REQUIRE(relays_feasible(t, R, 3) == exact);
    if (exact) REQUIRE(joint_connected(t, {w[0], w[1], w[2]}, R));  // sound: the witness works
    // Complete: no grid triple may connect what the search refused. The graph by its
    // definition: relays and the trackers' components as nodes, a relay joined to each
    // component it reaches and to each relay within R.
    const auto touched = touches(t, grid, R);  // (not a structured binding: clang 14 cannot capture one)
    const std::vector<unsigned>& touch = touched.first;
    const unsigned all = touched.second;
    const auto connected = [&](std::size_t a, std::size_t b, std::size_t c) {
      const std::array<std::size_t, 3> r{a, b, c};
      unsigned reached = touch[a];  // from relay a, grow over shared components and links
      std::array<bool, 3> in{true, false, false};
      for (int round = 0; round < 3; ++round) {
        for (int k = 1; k < 3; ++k) {
          if (in[k]) continue;
          bool joins = (touch[r[k]] & reached) != 0;
          for (int j = 0; j < 3 && !joins; ++j) joins = in[j] && (grid[r[j]] - grid[r[k]]).norm() <= R;
          if (joins) {
            in[k] = true;
            reached |= touch[r[k]];
          }
        }
      }
      return in[1] && in[2] && reached == all;
    };
    bool brute = false;
    for (std::size_t a = 0; a < grid.size() && !brute; ++a) {
      for (std::size_t b = a; b < grid.size() && !brute; ++b) {
        const unsigned ab = touch[a] | touch[b];
        for (std::size_t c = b; c < grid.size() && !brute; ++c) {
          if ((ab | touch[c]) == all) brute = connected(a, b, c) || connected(b, a, c) || connected(c, a, b);
        }
      }
    }
    if (brute) REQUIRE(exact);
    grid_found += brute ? 1 : 0;
    feasible += exact ? 1 : 0;
    loose += exact ? 0 : 1;
  }
  // A mix: the third relay connects some and not others (where the upper bound was
  // loose), and the grid (R / 4) finds most of what the search finds.
  CHECK(feasible > 0);
  CHECK(loose > 0);
  CHECK(grid_found >= feasible / 2);
}

TEST_CASE("K >= 3 relays: an upper bound from the widest gap and coverage, exact for a chain", "[network][bounds][relays]") {
  const double R = 1000.0;
  // A chain: two trackers d apart need ceil(d / R) - 1 relays in a line; the bound's
  // gap condition is exactly that, so it is exact here for every K.
  for (int k = 3; k <= 6; ++k) {
    for (const double d : {(k + 1) * R - 1.0, (k + 1) * R + 1.0}) {
      const std::vector<Vec2> two{Vec2(0, 0), Vec2(d, 0)};
      INFO("K = " << k << ", d = " << d);
      REQUIRE(relays_feasible(two, R, k) == (d <= (k + 1) * R));
    }
  }
  // Four trackers on a square of side 3 R: every gap 3 R needs two relays of its own
  // chain, three gaps of a spanning tree need more than three relays... but the bound
  // only knows the widest gap (3 R <= 4 R) and coverage (three relays touch three
  // corners, not four): refused at K = 3 by coverage, allowed at K = 4, where the truth
  // needs more (optimistic, as documented).
  const std::vector<Vec2> square{Vec2(0, 0), Vec2(3 * R, 0), Vec2(0, 3 * R), Vec2(3 * R, 3 * R)};
  REQUIRE_FALSE(relays_feasible(square, R, 2));
  REQUIRE_FALSE(relays_feasible(square, R, 3));
  REQUIRE(relays_feasible(square, R, 4));
  // Far apart: the gap condition refuses what coverage alone would allow.
  const std::vector<Vec2> far{Vec2(0, 0), Vec2(20 * R, 0), Vec2(40 * R, 0)};
  REQUIRE_FALSE(relays_feasible(far, R, 3));
  REQUIRE_FALSE(relays_feasible(far, R, 8));
  REQUIRE_THROWS(relays_feasible(far, R, 0));
  std::vector<std::vector<Vec2>> steps{square, far};
  REQUIRE(relays_feasible_steps(steps, R, 4) == 1);
  REQUIRE(relays_feasible_steps(steps, R, 1) == 0);
}
