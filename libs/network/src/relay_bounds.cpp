#include "uavrelay/network/relay_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/disk_graph.hpp"

namespace uavrelay::network {
namespace {

using Mask = std::uint64_t;

// The components of the trackers' graph, and which of them a point covers.
struct Coverage {
  std::vector<int> label;
  int components = 0;
  double reach_m = 0.0;
  Coverage(std::span<const Vec2> trackers, double range_m)
      : label(disk_graph_components(trackers, range_m)), reach_m(range_m * (1.0 + kFeasibilityRelTol)) {
    for (int l : label) components = std::max(components, l + 1);
    if (components > 64) throw std::invalid_argument("relay bounds: more than 64 components");
  }
  [[nodiscard]] Mask all() const { return components == 64 ? ~Mask{0} : (Mask{1} << components) - 1; }
  [[nodiscard]] Mask of(std::span<const Vec2> trackers, const Vec2& q) const {
    Mask m = 0;
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      if ((q - trackers[i]).squaredNorm() <= reach_m * reach_m) m |= Mask{1} << label[i];
    }
    return m;
  }
};

struct Candidate {
  Vec2 at;
  Mask covers;
};

}  // namespace

bool find_two_relay_points(std::span<const Vec2> trackers, double range_m, Vec2& p, Vec2& q) {
  if (trackers.empty()) {
    p = q = Vec2::Zero();
    return true;
  }
  const Coverage cov(trackers, range_m);
  if (find_multi_hop_point(trackers, range_m, p)) {  // one relay is enough; the second sits on it
    q = p;
    return true;
  }
  const Mask all = cov.all();
  const auto with_coverage = [&](const std::vector<Vec2>& points) {
    std::vector<Candidate> out;
    out.reserve(points.size());
    for (const Vec2& x : points) out.push_back({x, cov.of(trackers, x)});
    return out;
  };
  const double reach2 = cov.reach_m * cov.reach_m;
  const auto try_pairs = [&](const std::vector<Candidate>& a, const std::vector<Candidate>& b, bool same) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (std::size_t j = same ? i : 0; j < b.size(); ++j) {
        if ((a[i].covers | b[j].covers) != all) continue;
        if ((a[i].covers & b[j].covers) != 0 || (a[i].at - b[j].at).squaredNorm() <= reach2) {
          p = a[i].at;
          q = b[j].at;
          return true;
        }
      }
    }
    return false;
  };
  // Vertices of the arrangement (centres and pairwise intersections).
  const std::vector<Candidate> vertices = with_coverage(feasibility_candidates(trackers, range_m));
  if (try_pairs(vertices, vertices, true)) return true;
  // A vertex and its foot on every circle.
  std::vector<Vec2> feet;
  for (const Candidate& v : vertices) {
    for (const Vec2& c : trackers) {
      const Vec2 d = v.at - c;
      const double n = d.norm();
      if (n > 0.0) feet.push_back(c + (range_m / n) * d);
    }
  }
  if (try_pairs(vertices, with_coverage(feet), false)) return true;
  // Arc points facing each other on the line of two centres.
  std::vector<Vec2> facing;
  for (std::size_t a = 0; a < trackers.size(); ++a) {
    for (std::size_t b = 0; b < trackers.size(); ++b) {
      const Vec2 d = trackers[b] - trackers[a];
      const double n = d.norm();
      if (a != b && n > 0.0) facing.push_back(trackers[a] + (range_m / n) * d);
    }
  }
  const std::vector<Candidate> arcs = with_coverage(facing);
  return try_pairs(arcs, arcs, true);
}

bool relays_feasible(std::span<const Vec2> trackers, double range_m, int relays) {
  if (relays < 1) throw std::invalid_argument("relays_feasible: at least one relay");
  if (relays == 1) return multi_hop_feasible(trackers, range_m);
  Vec2 p, q;
  const bool two = find_two_relay_points(trackers, range_m, p, q);
  if (relays == 2 || two) return two;
  // K >= 3, two necessary conditions. (1) The widest gap G of the components' minimum
  // spanning tree (gap: the least tracker-tracker distance between two components)
  // must be bridged by a chain of relays alone: j relays span at most (j + 1) R, so
  // G <= (K + 1) R. (2) K vertices' coverages must hold every component.
  const Coverage cov(trackers, range_m);
  {
    const auto c = static_cast<std::size_t>(cov.components);  // >= 2 here (one relay was not enough)
    if (c < 2) return true;
    std::vector<double> gap(c * c, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      for (std::size_t j = 0; j < trackers.size(); ++j) {
        const auto a = static_cast<std::size_t>(cov.label[i]), b = static_cast<std::size_t>(cov.label[j]);
        if (a != b) gap[a * c + b] = std::min(gap[a * c + b], (trackers[i] - trackers[j]).norm());
      }
    }
    // Prim's tree; its widest edge is the bottleneck.
    std::vector<double> best(c, std::numeric_limits<double>::infinity());
    std::vector<char> in(c, 0);
    best[0] = 0.0;
    double widest = 0.0;
    for (std::size_t round = 0; round < c; ++round) {
      std::size_t next = c;
      for (std::size_t v = 0; v < c; ++v) {
        if (!in[v] && (next == c || best[v] < best[next])) next = v;
      }
      in[next] = 1;
      widest = std::max(widest, best[next]);
      for (std::size_t v = 0; v < c; ++v) best[v] = std::min(best[v], gap[next * c + v]);
    }
    if (widest > static_cast<double>(relays + 1) * cov.reach_m) return false;
  }
  std::vector<Mask> masks;
  for (const Vec2& x : feasibility_candidates(trackers, range_m)) masks.push_back(cov.of(trackers, x));
  std::sort(masks.begin(), masks.end());
  masks.erase(std::unique(masks.begin(), masks.end()), masks.end());
  // Depth-first set cover of at most `relays` sets: the lowest uncovered component
  // must be covered by one of the sets holding it.
  const Mask all = cov.all();
  const auto cover = [&](auto&& self, Mask have, int left) -> bool {
    if (have == all) return true;
    if (left == 0) return false;
    const Mask need = ~have & all;
    const Mask lowest = need & (~need + 1);
    for (Mask m : masks) {
      if ((m & lowest) != 0 && self(self, have | m, left - 1)) return true;
    }
    return false;
  };
  return cover(cover, Mask{0}, relays);
}

long relays_feasible_steps(const std::vector<std::vector<Vec2>>& positions, double range_m, int relays) {
  long n = 0;
  for (const auto& step : positions) n += relays_feasible(step, range_m, relays) ? 1 : 0;
  return n;
}

}  // namespace uavrelay::network
