#pragma once
// The Section VI bound for K relays (issue #14): with the trackers' true positions at
// one step, are there K relay positions that make the joint disk graph of trackers and
// relays connected? Relay-relay links have the same range R. Relay kinematics are
// ignored, so this bounds every planner with K relays.
//
// K = 1 is network::multi_hop_feasible. K = 2 is exact: two relays p, q connect every
// component of the trackers' own graph iff their coverage (the components with a
// tracker within R) jointly holds every component, and either they share a component
// or |p - q| <= R. Coverage only grows towards the vertices of the disks'
// arrangement, so the shared-component case needs only those vertices (the centres
// and pairwise circle intersections). The linked case needs, for the coverages
// T_p, T_q, that the regions I_p = cap of the disks of T_p and I_q come within R; the
// closest points of two such convex regions (bounded by arcs of radius R) are a
// vertex and a vertex, a vertex and its foot on a circle (c + R (v - c)/|v - c|), or a
// pair of arc points on the line of two centres (a + R u, b - R u, u from a to b). All
// of them are candidates, so the search is exact over finitely many points:
// O(N^4 + N^5) pairs, meant for N up to about 8.
// K = 3 is exact for up to kExactThreeRelayMaxTrackers trackers (issue #35, item 6):
// the three relays' own links are none, one pair, or a chain (a triangle holds one).
// Unlinked, each relay may sit on a vertex of maximal coverage; one linked pair is the
// two-relay search's linked candidates beside such a vertex; a chain p - q - r puts q
// in a convex region bounded by arcs of radius R and 2R around the trackers and R
// around the vertices, so q's candidates are those circles' crossings and leftmost
// points, and at each the ends' candidates are found the same way around the disk
// (q, R). O(N^4) middles times O(N^2) ends; a middle farther than 2 R from some
// component is skipped first. A refusal (every candidate tried) costs about 40 us at
// N = 8 and 0.9 ms at N = 16 (bench BM_ThreeRelaysRefused).
// K >= 4, and K = 3 with more trackers: an upper bound, not exact: two necessary
// conditions. The widest gap G of
// the components' minimum spanning tree (gap: the least tracker-tracker distance
// between two components) needs a chain of relays alone across it (j relays span at
// most (j + 1) R, so G <= (K + 1) R), and K arrangement vertices must jointly cover
// every component. Relays shared between gaps and the geometry of the chains are
// ignored, so "feasible" may be optimistic; "infeasible" is certain.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace uavrelay::network {

using Vec2 = Eigen::Vector2d;

/// Exact two-relay feasibility; `p`, `q` witness it (within R (1 + kFeasibilityRelTol)).
[[nodiscard]] bool find_two_relay_points(std::span<const Vec2> trackers, double range_m, Vec2& p, Vec2& q);

/// The most trackers for which relays_feasible answers K = 3 exactly (the issue asked
/// for 8; 16 costs 0.9 ms a refused step, and the cost grows as N^6).
inline constexpr std::size_t kExactThreeRelayMaxTrackers = 16;

/// Exact three-relay feasibility for any number of trackers (the cost is the caller's:
/// relays_feasible uses it up to kExactThreeRelayMaxTrackers); `relays` witness it
/// (within R (1 + kFeasibilityRelTol)).
[[nodiscard]] bool find_three_relay_points(std::span<const Vec2> trackers, double range_m, std::array<Vec2, 3>& relays);

enum class RelayBoundKind { kExact, kUpperBound };

/// What relays_feasible answers for this many trackers and relays.
[[nodiscard]] RelayBoundKind relays_bound_kind(std::size_t trackers, int relays);

/// The necessary conditions above for any K (true may be optimistic, false is certain).
[[nodiscard]] bool relays_upper_bound(std::span<const Vec2> trackers, double range_m, int relays);

/// Whether K relays can connect the trackers: exact for K = 1, K = 2 and K = 3 up to
/// kExactThreeRelayMaxTrackers trackers, else the upper bound (relays_bound_kind says
/// which). K >= 1. Throws std::invalid_argument for K < 1 or more than 64 components.
[[nodiscard]] bool relays_feasible(std::span<const Vec2> trackers, double range_m, int relays);

/// Feasible steps with K relays over a trajectory (positions[step][tracker]).
[[nodiscard]] long relays_feasible_steps(const std::vector<std::vector<Vec2>>& positions, double range_m, int relays);

}  // namespace uavrelay::network
