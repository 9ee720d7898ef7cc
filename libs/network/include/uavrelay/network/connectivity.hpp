#pragma once
// Probability that a random graph with independent edges is connected (the
// all-terminal reliability), which the paper computes by enumerating every edge
// subset (eq. 28, cost 2^(n(n-1)/2)).
#include <Eigen/Core>

namespace uavrelay::network {

/// Largest node count accepted by connectivity_probability (3^19 ~ 1.2e9 terms).
inline constexpr int kMaxReliabilityNodes = 20;

/// Exact probability that the graph on n nodes is connected when edge {a, b} is
/// present independently with probability p(a, b) (eq. 28).
///
/// Method: the subset recurrence over vertex sets containing node 0,
///   C(S) = 1 - sum over T, 0 in T, T a proper subset of S, of
///          C(T) * prod_{a in T, b in S\T} (1 - p_ab),
/// i.e. one minus the probability that the component of node 0 inside S is a
/// proper subset T. Terms are pushed from each T to every superset, with the cut
/// product built incrementally, so each term costs O(1).
/// Complexity: O(3^(n-1)) time and O(n 2^n) memory, independent of the number of
/// edges (the paper's enumeration is O(2^(n(n-1)/2))). When every p is 0 or 1 a
/// union-find answers in O(n^2).
///
/// Preconditions (else std::invalid_argument): p square, 1 <= n <= 20, entries in
/// [0, 1] and symmetric; the diagonal is ignored.
[[nodiscard]] double connectivity_probability(const Eigen::Ref<const Eigen::MatrixXd>& p);

/// Reference implementation by enumeration of all 2^(n(n-1)/2) edge subsets
/// (eq. 28 as the paper states it). For tests and n <= 7 only.
[[nodiscard]] double connectivity_probability_enumerate(const Eigen::Ref<const Eigen::MatrixXd>& p);

}  // namespace uavrelay::network
