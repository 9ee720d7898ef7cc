#pragma once
// Connectivity geometry of the seed paper, Section IV: the lens area of two disks
// (eq. 21), the relay-tracker link probability (eq. 22) and the tracker-tracker link
// probability (eq. 26-27). Positions are metres in the local ENU plane.
//
// Model (paper-notes §2-4): a tracker's true position is uniform on the disk of
// radius r (its uncertainty radius) around its estimate; a link exists when two
// UAVs are within the communication range R of each other.
#include <Eigen/Core>

namespace uavrelay::geometry {

using Vec2 = Eigen::Vector2d;

/// Area (m^2) of the intersection of a disk of radius `R_m` and a disk of radius
/// `r_m` whose centres are `d_m` apart (eq. 21), including the cases eq. 21 misses:
/// disjoint disks (d >= R + r) give 0 and a disk inside the other (d <= |R - r|)
/// gives pi * min(R, r)^2. Preconditions: R, r, d >= 0 and finite (else throws).
[[nodiscard]] double lens_area_m2(double R_m, double r_m, double d_m);

/// Probability that a relay at distance `d_m` from a tracker estimate reaches the
/// tracker, whose position is uniform on the disk of radius `r_m` (eq. 22):
/// rho = I(R, r, d) / (pi r^2). Edge cases (paper-notes §3): d >= R + r -> 0;
/// d <= R - r -> 1; r > R and d <= r - R -> R^2 / r^2; r = 0 -> 1 if d <= R else 0.
[[nodiscard]] double relay_link_probability(double R_m, double r_m, double d_m);

/// Probability that two trackers with independent positions, uniform on the disks
/// (c_i, r_i) and (c_j, r_j), are within `R_m` of each other (eq. 26-27):
///   p_ij = integral over x of rho(R, r_i, x) f(x; d_ij, r_j) dx,
/// where f is the density of the distance from c_i to a uniform point of disk j
/// (eq. 26, arccos argument clamped; 2x/r_j^2 where the circle of radius x lies
/// inside disk j). Where rho is constant (x <= |R - r_i| or x >= R + r_i) the integral
/// is that constant times a difference of the distance CDF, itself a lens area over
/// pi r_j^2, so it is exact; the rest is split where the density changes branch and
/// integrated by a 20-point Gauss-Legendre rule after the substitution
/// x = a + (b - a)(1 + sin(pi t / 2)) / 2, which removes the square-root endpoint
/// singularities: absolute error below 1e-9 (tested against tanh-sinh quadrature
/// and Monte Carlo). Exactly symmetric: the pair is put in a canonical order before
/// integrating. Zero radii reduce to eq. 22 or to a step at R.
[[nodiscard]] double tracker_link_probability(double R_m, const Vec2& c_i, double r_i_m,
                                              const Vec2& c_j, double r_j_m);

/// The same integral in the given order (disk i carries rho, disk j the density),
/// without canonical ordering; exposed so tests can check the symmetry of the model.
[[nodiscard]] double tracker_link_probability_ordered(double R_m, double d_m, double r_i_m,
                                                      double r_j_m);

}  // namespace uavrelay::geometry
