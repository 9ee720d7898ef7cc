#include <catch2/catch.hpp>
#include <cmath>
#include <random>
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

// Known answers. The first three are published elsewhere, so they check the
// generators, not just that nothing changed: SplitMix64's first outputs from state 0
// (Vigna's reference splitmix64.c: the n-th output is the mix of n x the golden
// gamma) and the C++ standard's check of mt19937_64 ([rand.predef]: the 10000th
// draw of a default-constructed engine is 9981545732273789042).
TEST_CASE("known answers: SplitMix64 and mt19937_64 against their references", "[rng][kat]") {
  constexpr std::uint64_t gamma = 0x9E3779B97F4A7C15ULL;
  REQUIRE(uavrelay::splitmix64(0) == 0xE220A8397B1DCDAFULL);
  REQUIRE(uavrelay::splitmix64(gamma) == 0x6E789E6AA1B965F4ULL);
  REQUIRE(uavrelay::splitmix64(2 * gamma) == 0x06C45D188009454FULL);
  std::mt19937_64 engine;
  engine.discard(9999);
  REQUIRE(engine() == 9981545732273789042ULL);
}

// Our own draws (seeding, uniform, polar normal, rejection index, seed derivation),
// recorded from this implementation: every sensor noise stream, every published
// number hangs off them. A change here is a deliberate change of every result:
// regenerate the golden traces (docs/formats.md) and say so.
TEST_CASE("known answers: uavrelay's draws and derived seeds", "[rng][kat]") {
  REQUIRE(uavrelay::derive_seed(1, 0) == 16860738450190168606ULL);
  REQUIRE(uavrelay::derive_seed(1, 2) == 165782222531465380ULL);
  REQUIRE(uavrelay::derive_seed(7, 3) == 17696724614108701210ULL);
  Rng r(1);
  REQUIRE(r.bits() == 9822250072823399003ULL);
  REQUIRE(r.bits() == 16467381930425171000ULL);
  REQUIRE(r.bits() == 16426749733908472274ULL);
  // Uniforms are exact (53 bits scaled by 2^-53); normals go through the C library's
  // log, which IEEE does not pin to the last bit: compared to 1e-15 relative.
  REQUIRE(r.uniform01() == 0.55531912817049378);
  REQUIRE(r.uniform01() == 0.11091316000070828);
  for (const double want : {-1.3976614032648524, -0.51467024587749333, 0.68237649488739316, -1.0171452357865634}) {
    REQUIRE(r.normal() == Approx(want).epsilon(1e-15));
  }
  for (const std::uint64_t want : {2ULL, 4ULL, 4ULL, 1ULL, 4ULL}) REQUIRE(r.index(7) == want);
}
