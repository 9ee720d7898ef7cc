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

/// eq. 28 for larger graphs (several relays: N + K nodes), with a stated error.
struct BoundedConnectivity {
  double value = 0.0;        ///< never below the exact probability
  double error_bound = 0.0;  ///< the exact probability is in [value - error_bound, value]
  int nodes_solved = 0;      ///< super-nodes left for the exact recurrence
};
/// Two steps. (1) Exact: the nodes joined by certain links (p = 1) are one super-node
/// (they are always connected), and the links between two super-nodes are one link of
/// probability 1 - prod(1 - p) (present iff one of them is); a graph whose possible
/// links (p > 0) do not connect it gives 0. This changes nothing in the probability.
/// (2) Bounded, only while more than `max_exact_nodes` super-nodes remain: the most
/// probable remaining link is taken as present and contracted too. Each such step can
/// only raise the result, by at most 1 - p of that link (the probability that it is
/// absent), so error_bound is the sum of those. Then the exact recurrence of
/// connectivity_probability on what is left. Accepts up to 64 nodes; max_exact_nodes in
/// 2..kMaxReliabilityNodes. At the ranges of the experiments most links are certain and
/// step (2) rarely runs (docs/performance.md).
[[nodiscard]] BoundedConnectivity connectivity_probability_bounded(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                                                   int max_exact_nodes = 14);

/// Reference implementation by enumeration of all 2^(n(n-1)/2) edge subsets
/// (eq. 28 as the paper states it). For tests and n <= 7 only.
[[nodiscard]] double connectivity_probability_enumerate(const Eigen::Ref<const Eigen::MatrixXd>& p);

}  // namespace uavrelay::network
