#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/network/connectivity.hpp"
#include "uavrelay/network/disk_graph.hpp"

using namespace uavrelay::network;
using uavrelay::Rng;

namespace {
Eigen::MatrixXd random_probabilities(Rng& rng, int n, double p_binary) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      double x = rng.uniform01();
      if (rng.uniform01() < p_binary) x = rng.uniform01() < 0.5 ? 0.0 : 1.0;
      p(a, b) = p(b, a) = x;
    }
  }
  return p;
}
}  // namespace

TEST_CASE("connectivity matches closed forms for 1, 2 and 3 nodes", "[network][reliability]") {
  REQUIRE(connectivity_probability(Eigen::MatrixXd::Zero(1, 1)) == 1.0);
  Eigen::MatrixXd p2(2, 2);
  p2 << 0, 0.37, 0.37, 0;
  REQUIRE(connectivity_probability(p2) == Approx(0.37).epsilon(1e-15));
  const double a = 0.2, b = 0.5, c = 0.9;
  Eigen::MatrixXd p3(3, 3);
  p3 << 0, a, b, a, 0, c, b, c, 0;
  // Connected iff at least two of the three edges are present.
  const double exact = a * b * c + a * b * (1 - c) + a * (1 - b) * c + (1 - a) * b * c;
  REQUIRE(connectivity_probability(p3) == Approx(exact).epsilon(1e-14));
}

TEST_CASE("connectivity equals brute-force edge-subset enumeration for n <= 6",
          "[network][reliability][property]") {
  Rng rng(123);
  for (int n = 2; n <= 6; ++n) {
    for (int trial = 0; trial < 25; ++trial) {
      const Eigen::MatrixXd p = random_probabilities(rng, n, trial % 3 == 0 ? 0.4 : 0.0);
      INFO("n=" << n << " trial=" << trial);
      REQUIRE(connectivity_probability(p) == Approx(connectivity_probability_enumerate(p)).margin(1e-12));
    }
  }
}

TEST_CASE("connectivity is invariant under relabelling of the nodes", "[network][reliability][property]") {
  Rng rng(321);
  for (int n : {5, 9, 12}) {
    const Eigen::MatrixXd p = random_probabilities(rng, n, 0.2);
    std::vector<int> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) std::swap(perm[static_cast<std::size_t>(i)], perm[rng.index(static_cast<std::uint64_t>(i + 1))]);
    Eigen::MatrixXd q(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) q(a, b) = p(perm[static_cast<std::size_t>(a)], perm[static_cast<std::size_t>(b)]);
    REQUIRE(connectivity_probability(q) == Approx(connectivity_probability(p)).margin(1e-12));
  }
}

TEST_CASE("a pendant node multiplies the reliability by its edge probability", "[network][reliability]") {
  Rng rng(99);
  const int n = 10;
  Eigen::MatrixXd p = random_probabilities(rng, n, 0.0);
  const double core = connectivity_probability(p);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n + 1, n + 1);
  q.topLeftCorner(n, n) = p;
  q(3, n) = q(n, 3) = 0.42;
  REQUIRE(connectivity_probability(q) == Approx(0.42 * core).epsilon(1e-12));
}

TEST_CASE("connectivity agrees with Monte Carlo up to 16 nodes (within 4 sigma)",
          "[network][reliability][montecarlo]") {
  Rng rng(2);
  for (int n : {8, 12, 16}) {
    Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) p(a, b) = p(b, a) = rng.uniform(0.05, 0.35);
    const double exact = connectivity_probability(p);
    const int samples = 100000;
    int connected = 0;
    for (int s = 0; s < samples; ++s) {
      UnionFind uf(static_cast<std::size_t>(n));
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
          if (rng.uniform01() < p(a, b)) uf.unite(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
      connected += uf.set_count() == 1;
    }
    const double mc = static_cast<double>(connected) / samples;
    INFO("n=" << n << " exact=" << exact << " mc=" << mc);
    REQUIRE(exact > 0.05);
    REQUIRE(exact < 0.95);
    REQUIRE(std::abs(mc - exact) < 4.0 * std::sqrt(exact * (1 - exact) / samples));
  }
}

TEST_CASE("0/1 edge probabilities give the union-find answer", "[network][reliability]") {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(4, 4);
  p(0, 1) = p(1, 0) = 1.0;
  p(2, 3) = p(3, 2) = 1.0;
  REQUIRE(connectivity_probability(p) == 0.0);
  p(1, 2) = p(2, 1) = 1.0;
  REQUIRE(connectivity_probability(p) == 1.0);
}

TEST_CASE("connectivity rejects malformed input", "[network][reliability]") {
  REQUIRE_THROWS_AS(connectivity_probability(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  REQUIRE_THROWS_AS(connectivity_probability(Eigen::MatrixXd::Zero(21, 21)), std::invalid_argument);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(3, 3);
  p(0, 1) = 0.5;
  REQUIRE_THROWS_AS(connectivity_probability(p), std::invalid_argument);  // not symmetric
  p(1, 0) = 0.5;
  p(0, 2) = p(2, 0) = 1.5;
  REQUIRE_THROWS_AS(connectivity_probability(p), std::invalid_argument);  // out of range
}

TEST_CASE("bounded connectivity: exact after contracting certain links, and within its stated bound beyond",
          "[network][fleet]") {
  uavrelay::Rng rng(2014);
  double worst_error = 0.0, worst_bound_used = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    // 3..10 nodes. The reference is the exact recurrence, itself checked against the
    // enumeration above; up to 6 nodes the enumeration is checked here too (7 nodes'
    // 2^21 subsets per trial made this test time out under the sanitizers).
    const int n = 3 + trial % 8;
    Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        // The regime of the planner: most links certain (0 or 1), a few uncertain.
        const double u = rng.uniform(0.0, 1.0);
        const double x = u < 0.35 ? 1.0 : (u < 0.6 ? 0.0 : rng.uniform(0.0, 1.0));
        p(a, b) = p(b, a) = x;
      }
    }
    const double exact = uavrelay::network::connectivity_probability(p);
    if (n <= 6) REQUIRE(exact == Approx(uavrelay::network::connectivity_probability_enumerate(p)).margin(1e-12));
    const auto full = uavrelay::network::connectivity_probability_bounded(p, 20);
    REQUIRE(full.error_bound == 0.0);
    REQUIRE(full.value == Approx(exact).margin(1e-12));
    for (int cap = 2; cap < n; ++cap) {
      const auto b = uavrelay::network::connectivity_probability_bounded(p, cap);
      REQUIRE(b.nodes_solved <= cap);
      REQUIRE(b.value >= exact - 1e-12);
      REQUIRE(b.value - b.error_bound <= exact + 1e-12);
      worst_error = std::max(worst_error, b.value - exact);
      worst_bound_used = std::max(worst_bound_used, b.error_bound);
    }
  }
  // The bound is used (the test exercises step 2), and it is not vacuous everywhere.
  REQUIRE(worst_bound_used > 0.0);
  REQUIRE(worst_error > 0.0);
  REQUIRE_THROWS_AS(uavrelay::network::connectivity_probability_bounded(Eigen::MatrixXd::Zero(3, 3), 1), std::invalid_argument);
}
