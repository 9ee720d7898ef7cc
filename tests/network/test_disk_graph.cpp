#include <catch2/catch.hpp>
#include <vector>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/network/disk_graph.hpp"

using namespace uavrelay::network;

namespace {
// Reference: depth-first search on the explicit adjacency.
std::vector<int> dfs_components(const std::vector<Vec2>& pts, double R) {
  std::vector<int> label(pts.size(), -1);
  int next = 0;
  for (std::size_t s = 0; s < pts.size(); ++s) {
    if (label[s] >= 0) continue;
    std::vector<std::size_t> stack{s};
    label[s] = next;
    while (!stack.empty()) {
      const std::size_t a = stack.back();
      stack.pop_back();
      for (std::size_t b = 0; b < pts.size(); ++b) {
        if (label[b] < 0 && (pts[a] - pts[b]).norm() <= R) {
          label[b] = next;
          stack.push_back(b);
        }
      }
    }
    ++next;
  }
  return label;
}
}  // namespace

TEST_CASE("disk graph components equal a depth-first search", "[network][disk]") {
  uavrelay::Rng rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const auto n = static_cast<std::size_t>(1 + rng.index(12));
    std::vector<Vec2> pts;
    for (std::size_t i = 0; i < n; ++i) pts.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10));
    const double R = rng.uniform(0.5, 4.0);
    const auto got = disk_graph_components(pts, R);
    REQUIRE(got == dfs_components(pts, R));
    int k = 0;
    for (int l : got) k = std::max(k, l + 1);
    REQUIRE(disk_graph_connected(pts, R) == (k == 1));
  }
}

TEST_CASE("disk graph edges include the range itself", "[network][disk]") {
  const std::vector<Vec2> pts{Vec2(0, 0), Vec2(3, 4)};
  REQUIRE(disk_graph_connected(pts, 5.0));
  REQUIRE_FALSE(disk_graph_connected(pts, 4.999));
  REQUIRE(star_connected(Vec2(1.5, 2), pts, 2.5));
  REQUIRE_FALSE(star_connected(Vec2(0, 0), pts, 4.0));
  REQUIRE(disk_graph_connected(std::vector<Vec2>{}, 1.0));
}
