#include "uavrelay/geometry/link_probability.hpp"

#include <algorithm>
#include <array>
#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace uavrelay::geometry {
namespace {

constexpr double kPi = boost::math::constants::pi<double>();

void require_non_negative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(std::string("geometry: ") + name +
                                " must be finite and non-negative, got " +
                                std::to_string(value));
  }
}

// g(a) = a - sin(a) cos(a): a circular segment of half-angle a has area rho^2 g(a).
// For small a the difference cancels, so use the series of (y - sin y) / 2, y = 2a.
double segment_factor(double a) {
  if (a > 0.25) return a - 0.5 * std::sin(2.0 * a);
  const double y2 = 4.0 * a * a;
  double term = 2.0 * a * y2 / 6.0;  // y^3 / 3!
  double sum = 0.0;
  for (int n = 3; term != 0.0 && std::abs(term) > 1e-17 * sum; n += 2) {
    sum += term;
    term *= -y2 / ((n + 1.0) * (n + 2.0));
  }
  return 0.5 * sum;
}

// Half-angle, seen from the centre of circle A (radius A), of the arc of that circle
// that lies inside the disk B (radius B, centres d apart): pi when the whole circle
// is inside, 0 when none of it is. eq. 21 and eq. 26 write it as an arccos, which
// loses digits when the argument is near 1 (R >> r, the paper's regime: R = 50
// km, r = 300 m gives errors of ~1e-7 in rho; R = 1e9 m, r = 1 m all digits). Here it is atan2 of the half-chord h and the centre-to-chord
// distance, with h^2 formed from factors that are differences of the inputs.
double half_angle(double A, double B, double d) {
  if (d + A <= B) return kPi;
  if (d >= A + B || A >= d + B) return 0.0;
  const double xA = ((d - B) * (d + B) + A * A) / (2.0 * d);
  // h^2 = A^2 - xA^2 = (A + B - d)(d + A - B)(d - A + B)(d + A + B) / (4 d^2).
  const double k = (A + B - d) * (d + A - B) * (d - A + B) * (d + A + B);
  const double h = 0.5 * std::sqrt(std::max(0.0, k)) / d;
  return std::atan2(h, xA);
}

// Lens area without argument checks (hot path of the quadrature): the sum of the two
// circular segments cut by the common chord; equal to eq. 21 in exact arithmetic.
double lens_area_unchecked(double R, double r, double d) {
  if (d >= R + r) return 0.0;
  if (d <= std::abs(R - r)) {
    const double m = std::min(R, r);
    return kPi * m * m;
  }
  return R * R * segment_factor(half_angle(R, r, d)) + r * r * segment_factor(half_angle(r, R, d));
}

double rho_unchecked(double R, double r, double d) {
  if (r == 0.0) return d <= R ? 1.0 : 0.0;
  if (d >= R + r) return 0.0;
  if (d <= R - r) return 1.0;
  if (r > R && d <= r - R) return (R * R) / (r * r);
  return std::clamp(lens_area_unchecked(R, r, d) / (kPi * r * r), 0.0, 1.0);
}

// Density of |c_i - P| for P uniform on the disk (c_j, r_j), |c_i - c_j| = d (eq. 26).
double distance_density(double x, double d, double r_j) {
  if (x <= 0.0) return 0.0;
  if (d == 0.0) return x <= r_j ? 2.0 * x / (r_j * r_j) : 0.0;
  return 2.0 * x / (kPi * r_j * r_j) * half_angle(x, r_j, d);
}

// Nodes and weights of the clustered rule: Gauss-Legendre t_k, w_k on [-1, 1] mapped
// by x = mid + half sin(pi t / 2), so node k sits at mid + half s_k with weight
// half * c_k, c_k = w_k (pi / 2) cos(pi t_k / 2). Computed once.
constexpr unsigned kRulePoints = 20;
struct ClusteredRule {
  std::array<double, kRulePoints> s{};
  std::array<double, kRulePoints> c{};
  ClusteredRule() {
    using Rule = boost::math::quadrature::gauss<double, kRulePoints>;
    const auto& t = Rule::abscissa();
    const auto& w = Rule::weights();
    unsigned k = 0;
    for (unsigned i = 0; i < t.size(); ++i) {
      for (double sign : {1.0, -1.0}) {
        if (t[i] == 0.0 && sign < 0.0) continue;
        s[k] = std::sin(0.5 * kPi * sign * t[i]);
        c[k] = w[i] * 0.5 * kPi * std::cos(0.5 * kPi * t[i]);
        ++k;
      }
    }
  }
};

// Integral of g over [a, b] after x = a + (b - a)(1 + sin(pi t / 2)) / 2, t in [-1, 1]:
// the Jacobian vanishes at both ends, which removes square-root endpoint singularities.
template <class G>
double integrate_clustered(G&& g, double a, double b) {
  static const ClusteredRule rule;
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  double sum = 0.0;
  for (unsigned k = 0; k < kRulePoints; ++k) sum += rule.c[k] * g(mid + half * rule.s[k]);
  return half * sum;
}

// P(|c_i - P| <= x) for P uniform on disk j: the lens of radii x and r_j over the disk.
double distance_cdf(double x, double d, double r_j) {
  if (x <= 0.0) return 0.0;
  return std::min(1.0, lens_area_unchecked(x, r_j, d) / (kPi * r_j * r_j));
}

}  // namespace

double lens_area_m2(double R_m, double r_m, double d_m) {
  require_non_negative(R_m, "R_m");
  require_non_negative(r_m, "r_m");
  require_non_negative(d_m, "d_m");
  return lens_area_unchecked(R_m, r_m, d_m);
}

double relay_link_probability(double R_m, double r_m, double d_m) {
  require_non_negative(R_m, "R_m");
  require_non_negative(r_m, "r_m");
  require_non_negative(d_m, "d_m");
  return rho_unchecked(R_m, r_m, d_m);
}

double tracker_link_probability_ordered(double R_m, double d_m, double r_i_m, double r_j_m) {
  require_non_negative(R_m, "R_m");
  require_non_negative(d_m, "d_m");
  require_non_negative(r_i_m, "r_i_m");
  require_non_negative(r_j_m, "r_j_m");
  const double R = R_m;
  const double d = d_m;
  const double ri = r_i_m;
  const double rj = r_j_m;
  if (ri == 0.0 && rj == 0.0) return d <= R ? 1.0 : 0.0;
  // Whole-support shortcuts: all pairs too far apart, or all within range.
  if (d >= R + ri + rj) return 0.0;
  if (d + ri + rj <= R) return 1.0;
  if (rj == 0.0) return rho_unchecked(R, ri, d);
  if (ri == 0.0) return rho_unchecked(R, rj, d);

  const double a = std::max(0.0, d - rj);
  const double b = d + rj;
  // rho(R, r_i, x) is constant outside [|R - r_i|, R + r_i]: 1 (or R^2 / r_i^2 when
  // r_i > R) below, 0 above. There the integral is that constant times a difference
  // of the distance CDF, exactly; only the middle piece needs quadrature. It is split
  // where the density changes branch (x = r_j - d, inside only when d < r_j).
  const double lo_kink = std::abs(R - ri);
  const double hi_kink = R + ri;
  const double inner_rho = ri > R ? (R * R) / (ri * ri) : 1.0;
  double total = 0.0;
  if (a < lo_kink) {
    total += inner_rho * (distance_cdf(std::min(b, lo_kink), d, rj) - distance_cdf(a, d, rj));
  }
  const double qa = std::max(a, lo_kink);
  const double qb = std::min(b, hi_kink);
  if (qb > qa) {
    const auto integrand = [&](double x) { return rho_unchecked(R, ri, x) * distance_density(x, d, rj); };
    const double split = rj - d;
    if (split > qa && split < qb) {
      total += integrate_clustered(integrand, qa, split) + integrate_clustered(integrand, split, qb);
    } else {
      total += integrate_clustered(integrand, qa, qb);
    }
  }
  return std::clamp(total, 0.0, 1.0);
}

double tracker_link_probability(double R_m, const Vec2& c_i, double r_i_m, const Vec2& c_j,
                                double r_j_m) {
  if (!c_i.allFinite() || !c_j.allFinite()) {
    throw std::invalid_argument("geometry: tracker centres must be finite");
  }
  const double d = (c_i - c_j).norm();
  // Canonical order: the smaller disk carries rho. The value is symmetric in the
  // model; the order only fixes which rounding errors occur, so p_ij == p_ji exactly.
  if (r_i_m <= r_j_m) return tracker_link_probability_ordered(R_m, d, r_i_m, r_j_m);
  return tracker_link_probability_ordered(R_m, d, r_j_m, r_i_m);
}

}  // namespace uavrelay::geometry
