#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "uavrelay/core/rng.hpp"

using uavrelay::Rng;

TEST_CASE("same seed gives the same draws, different seeds differ", "[rng]") {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) {
    REQUIRE(a.normal() == b.normal());
    REQUIRE(a.uniform01() == b.uniform01());
    REQUIRE(a.index(7) == b.index(7));
  }
  Rng d(42), e(43);
  int same = 0;
  for (int i = 0; i < 100; ++i) same += d.bits() == e.bits();
  REQUIRE(same == 0);
}

TEST_CASE("uniform index is unbiased within 4 sigma", "[rng]") {
  Rng rng(7);
  const int n = 3, draws = 300000;
  std::vector<int> count(n);
  for (int i = 0; i < draws; ++i) ++count[static_cast<std::size_t>(rng.index(n))];
  const double p = 1.0 / n, sigma = std::sqrt(draws * p * (1 - p));
  for (int c : count) REQUIRE(std::abs(c - draws * p) < 4 * sigma);
  REQUIRE_THROWS_AS(rng.index(0), std::invalid_argument);
}

TEST_CASE("normal draws have mean 0 and variance 1 within 4 sigma", "[rng]") {
  Rng rng(11);
  const int n = 200000;
  double s = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    s += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  const double mean = s / n, var = s2 / n;
  REQUIRE(std::abs(mean) < 4.0 / std::sqrt(n));
  REQUIRE(std::abs(var - 1.0) < 4.0 * std::sqrt(2.0 / n));
  REQUIRE(std::abs(s4 / n - 3.0) < 4.0 * std::sqrt(96.0 / n));  // kurtosis of N(0,1)
}

TEST_CASE("derived seeds are distinct per stream", "[rng]") {
  REQUIRE(uavrelay::derive_seed(1, 1) != uavrelay::derive_seed(1, 2));
  REQUIRE(uavrelay::derive_seed(1, 1) != uavrelay::derive_seed(2, 1));
  REQUIRE(uavrelay::derive_seed(5, 9) == uavrelay::derive_seed(5, 9));
}
