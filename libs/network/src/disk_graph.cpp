#include "uavrelay/network/disk_graph.hpp"

#include <numeric>
#include <stdexcept>

namespace uavrelay::network {

UnionFind::UnionFind(std::size_t n) : parent_(n), size_(n, 1), sets_(n) {
  std::iota(parent_.begin(), parent_.end(), std::size_t{0});
}

std::size_t UnionFind::find(std::size_t a) {
  while (parent_[a] != a) {
    parent_[a] = parent_[parent_[a]];
    a = parent_[a];
  }
  return a;
}

bool UnionFind::unite(std::size_t a, std::size_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
  --sets_;
  return true;
}

namespace {
UnionFind build(std::span<const Vec2> points, double range_m) {
  if (!(range_m >= 0.0)) throw std::invalid_argument("disk graph: range_m must be >= 0");
  UnionFind uf(points.size());
  const double r2 = range_m * range_m;
  for (std::size_t a = 0; a < points.size(); ++a) {
    for (std::size_t b = a + 1; b < points.size(); ++b) {
      if ((points[a] - points[b]).squaredNorm() <= r2) uf.unite(a, b);
    }
  }
  return uf;
}
}  // namespace

std::vector<int> disk_graph_components(std::span<const Vec2> points, double range_m) {
  UnionFind uf = build(points, range_m);
  std::vector<int> label(points.size(), -1);
  std::vector<int> root_label(points.size(), -1);
  int next = 0;
  for (std::size_t a = 0; a < points.size(); ++a) {
    const std::size_t root = uf.find(a);
    if (root_label[root] < 0) root_label[root] = next++;
    label[a] = root_label[root];
  }
  return label;
}

bool disk_graph_connected(std::span<const Vec2> points, double range_m) {
  if (points.size() <= 1) return true;
  return build(points, range_m).set_count() == 1;
}

bool star_connected(const Vec2& hub, std::span<const Vec2> points, double range_m) {
  const double r2 = range_m * range_m;
  for (const Vec2& p : points) {
    if ((p - hub).squaredNorm() > r2) return false;
  }
  return true;
}

}  // namespace uavrelay::network
