#pragma once
// Theoretical limits on network lifetime (paper Section VI, generalised to any
// number of trackers as in paper-notes §12). With the trackers' true positions at
// one step, is there any relay position that makes the network connected?
// Relay kinematics are ignored: this is an upper bound for every planner.
#include <Eigen/Core>
#include <span>
#include <vector>

namespace uavrelay::network {

using Vec2 = Eigen::Vector2d;

/// Relative tolerance on the range when testing candidate points: a point counts as
/// within range of p when |q - p| <= range_m * (1 + kFeasibilityRelTol). It absorbs
/// the rounding of circle-circle intersection points (tangent disks).
inline constexpr double kFeasibilityRelTol = 1e-9;

/// Single-hop feasible <=> the disks (p_i, R) have a common point. Exact test over
/// the candidate points (disk centres and pairwise circle intersections), O(N^3).
[[nodiscard]] bool single_hop_feasible(std::span<const Vec2> trackers, double range_m);

/// Multi-hop feasible <=> some point lies within R of at least one tracker of every
/// connected component of the trackers' own disk graph (then the relay bridges all
/// components). Exact over the same candidate points, O(N^3). True for N <= 1 and
/// whenever the trackers are already connected.
[[nodiscard]] bool multi_hop_feasible(std::span<const Vec2> trackers, double range_m);

/// A relay position witnessing feasibility, if any (same candidates as above).
[[nodiscard]] bool find_single_hop_point(std::span<const Vec2> trackers, double range_m, Vec2& out);
[[nodiscard]] bool find_multi_hop_point(std::span<const Vec2> trackers, double range_m, Vec2& out);

/// Feasible-step counts over a trajectory (positions[step][tracker]).
struct LifetimeBound {
  long steps = 0;
  long single_hop_feasible_steps = 0;
  long multi_hop_feasible_steps = 0;
};

/// Maximum lifetime = feasible steps (x step duration) over the whole trajectory.
[[nodiscard]] LifetimeBound lifetime_bound(const std::vector<std::vector<Vec2>>& positions,
                                           double range_m);

/// The candidate points: every centre and every pairwise circle intersection of the
/// circles of radius range_m around the trackers.
[[nodiscard]] std::vector<Vec2> feasibility_candidates(std::span<const Vec2> trackers,
                                                       double range_m);

}  // namespace uavrelay::network
