// Boost 1.74 tanh_sinh mis-handles its own left-endpoint branch in a BOOST_ASSERT
// (position is overwritten by the else branch), which fires in debug builds only.
#define BOOST_DISABLE_ASSERTS
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/geometry/link_probability.hpp"

using namespace uavrelay::geometry;
using uavrelay::Rng;
constexpr double kPi = std::numbers::pi;

namespace {
// A uniform point of the disk (c, r).
Vec2 uniform_in_disk(Rng& rng, const Vec2& c, double r) {
  const double s = r * std::sqrt(rng.uniform01());
  const double a = rng.uniform(0.0, 2.0 * kPi);
  return c + s * Vec2(std::cos(a), std::sin(a));
}

// Independent implementation of eq. 21 and eq. 26 as printed (arccos forms), in
// long double, for reference values.
template <class T = long double>
T lens_reference(T R, T r, T d) {
  if (d >= R + r) return T(0);
  if (d <= std::fabs(R - r)) return std::acos(T(-1)) * std::min(R, r) * std::min(R, r);
  const T a1 = std::acos(std::clamp((R * R - r * r + d * d) / (2 * d * R), T(-1), T(1)));
  const T a2 = std::acos(std::clamp((r * r - R * R + d * d) / (2 * d * r), T(-1), T(1)));
  const T k = (R + r + d) * (R - r + d) * (-R + r + d) * (R + r - d);
  return R * R * a1 + r * r * a2 - T(0.5) * std::sqrt(std::max(T(0), k));
}

// p_ij by tanh-sinh quadrature (double-exponential, robust to the square-root
// endpoint singularities) on each piece between the integrand's kinks.
double tracker_reference(double R, double d, double ri, double rj) {
  const long double pi = std::acos(-1.0L);
  const auto integrand = [&](double x) {
    if (x <= 0.0) return 0.0;
    const long double rho = lens_reference<long double>(R, ri, x) / (pi * ri * ri);
    long double c = (static_cast<long double>(x) * x - static_cast<long double>(rj) * rj +
                     static_cast<long double>(d) * d) / (2.0L * d * x);
    const long double f = 2.0L * x / (pi * rj * rj) * std::acos(std::clamp(c, -1.0L, 1.0L));
    return static_cast<double>(rho * f);
  };
  boost::math::quadrature::tanh_sinh<double> ts;
  const double a = std::max(0.0, d - rj), b = d + rj;
  std::vector<double> cuts{a, b};
  for (double k : {std::abs(R - ri), R + ri, std::abs(rj - d)}) if (k > a && k < b) cuts.push_back(k);
  std::sort(cuts.begin(), cuts.end());
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    // Pieces shrunk by 1e-13 of their width: Boost's debug assertions reject nodes
    // that round onto an endpoint; the integrand is bounded, so the loss is < 1e-12.
    const double w = cuts[k + 1] - cuts[k];
    if (w > 0) total += ts.integrate(integrand, cuts[k] + 1e-13 * w, cuts[k + 1] - 1e-13 * w, 1e-13);
  }
  return total;
}
}  // namespace

TEST_CASE("lens area matches closed forms", "[geometry][lens]") {
  // Two unit circles one radius apart: 2 pi / 3 - sqrt(3) / 2.
  REQUIRE(lens_area_m2(1.0, 1.0, 1.0) == Approx(2.0 * kPi / 3.0 - std::sqrt(3.0) / 2.0).epsilon(1e-14));
  // Two unit circles centred on each other's boundary at d = sqrt(2): a quarter lens pair.
  REQUIRE(lens_area_m2(1.0, 1.0, std::sqrt(2.0)) == Approx(kPi / 2.0 - 1.0).epsilon(1e-13));
  // Disjoint, tangent, contained.
  REQUIRE(lens_area_m2(3.0, 1.0, 4.0) == 0.0);
  REQUIRE(lens_area_m2(3.0, 1.0, 5.0) == 0.0);
  REQUIRE(lens_area_m2(3.0, 1.0, 2.0) == Approx(kPi).epsilon(1e-15));
  REQUIRE(lens_area_m2(3.0, 1.0, 0.5) == Approx(kPi).epsilon(1e-15));
  REQUIRE(lens_area_m2(1.0, 3.0, 0.5) == Approx(kPi).epsilon(1e-15));
  REQUIRE(lens_area_m2(2.0, 2.0, 0.0) == Approx(4.0 * kPi).epsilon(1e-15));
  REQUIRE_THROWS_AS(lens_area_m2(-1.0, 1.0, 1.0), std::invalid_argument);
  REQUIRE_THROWS_AS(lens_area_m2(1.0, 1.0, NAN), std::invalid_argument);
}

TEST_CASE("lens area is continuous at the containment boundaries", "[geometry][lens]") {
  for (double R : {1.0, 5.0, 1.0e5}) {
    for (double r : {0.3, 1.0, 2.0}) {
      const double inner = std::abs(R - r), outer = R + r, h = 1e-12 * (R + r);
      if (inner > h) REQUIRE(lens_area_m2(R, r, inner + h) == Approx(kPi * std::min(R, r) * std::min(R, r)).epsilon(1e-6));
      REQUIRE(lens_area_m2(R, r, outer - h) == Approx(0.0).margin(1e-6 * std::min(R, r) * std::min(R, r)));
    }
  }
}

TEST_CASE("lens area agrees with Monte Carlo within 4 sigma", "[geometry][lens][montecarlo]") {
  Rng rng(2024);
  const double R = 1.0, r = 0.7, d = 1.2;
  const int n = 1000000;
  int hits = 0;
  for (int k = 0; k < n; ++k) hits += (uniform_in_disk(rng, Vec2(d, 0), r).norm() <= R);
  const double p = static_cast<double>(hits) / n;
  const double exact = lens_area_m2(R, r, d) / (kPi * r * r);
  REQUIRE(std::abs(p - exact) < 4.0 * std::sqrt(exact * (1 - exact) / n));
}

TEST_CASE("relay link probability covers every containment case", "[geometry][relay]") {
  // d >= R + r -> 0; d <= R - r -> 1.
  REQUIRE(relay_link_probability(100.0, 10.0, 110.0) == 0.0);
  REQUIRE(relay_link_probability(100.0, 10.0, 200.0) == 0.0);
  REQUIRE(relay_link_probability(100.0, 10.0, 90.0) == 1.0);
  REQUIRE(relay_link_probability(100.0, 10.0, 0.0) == 1.0);
  // r > R and d <= r - R: the relay's disk lies inside the tracker's: R^2 / r^2.
  REQUIRE(relay_link_probability(10.0, 100.0, 0.0) == Approx(0.01).epsilon(1e-15));
  REQUIRE(relay_link_probability(10.0, 100.0, 90.0) == Approx(0.01).epsilon(1e-15));
  REQUIRE(relay_link_probability(10.0, 100.0, 90.0 + 1e-7) == Approx(0.01).epsilon(1e-6));
  // r = 0: a step at d = R.
  REQUIRE(relay_link_probability(100.0, 0.0, 100.0) == 1.0);
  REQUIRE(relay_link_probability(100.0, 0.0, 100.0 + 1e-9) == 0.0);
  // Half the tracker disk inside when R is huge and d = R: tends to 1/2.
  REQUIRE(relay_link_probability(1.0e9, 1.0, 1.0e9) == Approx(0.5).margin(1e-6));
  // Monotone non-increasing in d.
  double prev = 1.0;
  for (double d = 0; d <= 130.0; d += 0.25) {
    const double p = relay_link_probability(100.0, 20.0, d);
    REQUIRE(p <= prev + 1e-15);
    prev = p;
  }
}

TEST_CASE("tracker link probability agrees with Monte Carlo (1e6 samples, 4 sigma)",
          "[geometry][tracker][montecarlo]") {
  struct Case { double R, d, ri, rj; };
  const Case cases[] = {
      {1.0, 1.2, 0.5, 0.4},    // partial overlap on both sides
      {1.0, 0.3, 0.8, 0.9},    // centres inside each other's disks
      {1.0, 1.0, 0.1, 1.5},    // one large uncertainty disk
      {50000.0, 50300.0, 350.0, 250.0},  // paper scale, near the range limit
  };
  Rng rng(77);
  for (const Case& c : cases) {
    const int n = 1000000;
    int hits = 0;
    for (int k = 0; k < n; ++k) {
      const Vec2 a = uniform_in_disk(rng, Vec2(0, 0), c.ri);
      const Vec2 b = uniform_in_disk(rng, Vec2(c.d, 0), c.rj);
      hits += ((a - b).norm() <= c.R);
    }
    const double mc = static_cast<double>(hits) / n;
    const double p = tracker_link_probability(c.R, Vec2(0, 0), c.ri, Vec2(c.d, 0), c.rj);
    INFO("R=" << c.R << " d=" << c.d << " ri=" << c.ri << " rj=" << c.rj << " p=" << p << " mc=" << mc);
    REQUIRE(std::abs(mc - p) < 4.0 * std::sqrt(std::max(p * (1 - p), 1e-12) / n) + 1e-12);
  }
}

TEST_CASE("tracker link probability is accurate to 1e-9 against adaptive quadrature",
          "[geometry][tracker]") {
  Rng rng(5);
  for (int k = 0; k < 200; ++k) {
    const double R = rng.uniform(0.5, 2.0);
    const double ri = rng.uniform(0.05, 1.5), rj = rng.uniform(0.05, 1.5);
    const double d = rng.uniform(std::max(0.0, R - ri - rj - 0.2), R + ri + rj + 0.1);
    if (d == 0.0) continue;
    const double p = tracker_link_probability_ordered(R, d, ri, rj);
    INFO("R=" << R << " d=" << d << " ri=" << ri << " rj=" << rj);
    REQUIRE(std::abs(p - tracker_reference(R, d, ri, rj)) <= 1e-9);
  }
  // The paper's regime: R = 100 km, r = 250..350 m, d across the partial-overlap band.
  for (double d = 100000.0 - 650.0; d <= 100000.0 + 650.0; d += 50.0) {
    INFO("paper regime d=" << d);
    REQUIRE(std::abs(tracker_link_probability_ordered(1e5, d, 350.0, 250.0) -
                     tracker_reference(1e5, d, 350.0, 250.0)) <= 1e-9);
  }
}

TEST_CASE("link probabilities stay accurate when R >> r (the paper's regime)", "[geometry][relay]") {
  // eq. 21 evaluated naively in double is off by ~1e-7 here (all digits at R = 1e9 m,
  // r = 1 m); the long double
  // reference keeps about 1e-11 absolute accuracy on rho.
  double worst_naive = 0.0;
  for (double R : {50000.0, 100000.0, 200000.0}) {
    for (double r : {250.0, 300.0, 350.0}) {
      for (double frac = -0.99; frac <= 0.99; frac += 0.09) {
        const double d = R + frac * r;
        const double ref = static_cast<double>(lens_reference<long double>(R, r, d) / (std::acos(-1.0L) * r * r));
        INFO("R=" << R << " r=" << r << " d=" << d);
        REQUIRE(std::abs(relay_link_probability(R, r, d) - ref) <= 1e-10);
        const double naive = static_cast<double>(lens_reference<double>(R, r, d)) / (kPi * r * r);
        worst_naive = std::max(worst_naive, std::abs(naive - ref));
      }
    }
  }
  REQUIRE(worst_naive > 1e-8);  // the reason for the stable formulation
  REQUIRE(relay_link_probability(1.0e9, 1.0, 1.0e9) == Approx(0.5).margin(1e-6));
}

TEST_CASE("tracker link probability is symmetric in its two trackers", "[geometry][tracker]") {
  Rng rng(9);
  for (int k = 0; k < 500; ++k) {
    const double R = 1.0;
    const double ri = rng.uniform(0.0, 1.5), rj = rng.uniform(0.0, 1.5);
    const Vec2 ci(rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Vec2 cj(rng.uniform(-2, 2), rng.uniform(-2, 2));
    // The public function is exactly symmetric...
    REQUIRE(tracker_link_probability(R, ci, ri, cj, rj) == tracker_link_probability(R, cj, rj, ci, ri));
    // ...and the two integration orders of the model agree, which checks the model.
    const double d = (ci - cj).norm();
    REQUIRE(std::abs(tracker_link_probability_ordered(R, d, ri, rj) -
                     tracker_link_probability_ordered(R, d, rj, ri)) <= 1e-9);
  }
}

TEST_CASE("tracker link probability reduces to the relay link and to a step", "[geometry][tracker]") {
  REQUIRE(tracker_link_probability_ordered(1.0, 1.1, 0.3, 0.0) == relay_link_probability(1.0, 0.3, 1.1));
  REQUIRE(tracker_link_probability_ordered(1.0, 1.1, 0.0, 0.3) == relay_link_probability(1.0, 0.3, 1.1));
  REQUIRE(tracker_link_probability_ordered(1.0, 1.0, 0.0, 0.0) == 1.0);
  REQUIRE(tracker_link_probability_ordered(1.0, 1.0 + 1e-12, 0.0, 0.0) == 0.0);
  // Entirely out of and entirely within range.
  REQUIRE(tracker_link_probability_ordered(1.0, 2.0, 0.5, 0.5) == 0.0);
  REQUIRE(tracker_link_probability_ordered(1.0, 0.0, 0.5, 0.5) == 1.0);
  REQUIRE(tracker_link_probability_ordered(1.0, 0.5, 0.2, 0.3) == 1.0);
  // Continuity at the whole-support boundaries.
  REQUIRE(tracker_link_probability_ordered(1.0, 2.0 - 1e-9, 0.5, 0.5) == Approx(0.0).margin(1e-9));
  REQUIRE(tracker_link_probability_ordered(1.0, 1e-9, 0.5, 0.5) == Approx(1.0).margin(1e-9));
}
