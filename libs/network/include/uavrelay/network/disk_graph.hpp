#pragma once
// Deterministic disk graphs: nodes are points in the ENU plane, an edge joins two
// nodes no more than `range_m` apart (the scoring model, paper-notes §11).
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace uavrelay::network {

using Vec2 = Eigen::Vector2d;

/// Disjoint-set forest with path halving and union by size.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n);
  std::size_t find(std::size_t a);
  /// Joins the sets of a and b; returns true when they were different.
  bool unite(std::size_t a, std::size_t b);
  [[nodiscard]] std::size_t set_count() const { return sets_; }

 private:
  std::vector<std::size_t> parent_;
  std::vector<std::size_t> size_;
  std::size_t sets_;
};

/// Component label per node (labels 0..k-1 in order of first appearance).
[[nodiscard]] std::vector<int> disk_graph_components(std::span<const Vec2> points, double range_m);

/// Whether the disk graph of the points is connected (true for 0 or 1 point).
[[nodiscard]] bool disk_graph_connected(std::span<const Vec2> points, double range_m);

/// Whether every point is within range_m of `hub` (the single-hop star).
[[nodiscard]] bool star_connected(const Vec2& hub, std::span<const Vec2> points, double range_m);

}  // namespace uavrelay::network
