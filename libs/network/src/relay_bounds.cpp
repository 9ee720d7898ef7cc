#include "uavrelay/network/relay_bounds.hpp"

#include <algorithm>
#include <array>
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

// Where two linked relays need to be looked for (the header's K = 2 argument): the
// arrangement's vertices, each vertex's foot on every circle, and arc points facing
// each other on the line of two centres; each with its coverage.
struct LinkedPairCandidates {
  std::vector<Candidate> vertices, feet, arcs;
};

LinkedPairCandidates linked_pair_candidates(std::span<const Vec2> trackers, double range_m, const Coverage& cov) {
  LinkedPairCandidates out;
  const auto add = [&](std::vector<Candidate>& to, const Vec2& x) { to.push_back({x, cov.of(trackers, x)}); };
  for (const Vec2& v : feasibility_candidates(trackers, range_m)) add(out.vertices, v);
  for (const Candidate& v : out.vertices) {
    for (const Vec2& c : trackers) {
      const Vec2 d = v.at - c;
      const double n = d.norm();
      if (n > 0.0) add(out.feet, c + (range_m / n) * d);
    }
  }
  for (std::size_t a = 0; a < trackers.size(); ++a) {
    for (std::size_t b = 0; b < trackers.size(); ++b) {
      const Vec2 d = trackers[b] - trackers[a];
      const double n = d.norm();
      if (a != b && n > 0.0) add(out.arcs, trackers[a] + (range_m / n) * d);
    }
  }
  return out;
}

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
  const LinkedPairCandidates c = linked_pair_candidates(trackers, range_m, cov);
  return try_pairs(c.vertices, c.vertices, true) || try_pairs(c.vertices, c.feet, false) || try_pairs(c.arcs, c.arcs, true);
}

namespace {

// The intersections of the circles (a, ra) and (b, rb); tangent within the tolerance
// counts as one point (the foot of a tangency is where the search's witnesses sit).
void circle_intersections(const Vec2& a, double ra, const Vec2& b, double rb, double slack_m, std::vector<Vec2>& out) {
  const Vec2 delta = b - a;
  const double d = delta.norm();
  if (d == 0.0 || d > ra + rb + slack_m || d < std::abs(ra - rb) - slack_m) return;
  const double along = std::clamp((d * d + ra * ra - rb * rb) / (2.0 * d), -ra, ra);
  const double h = std::sqrt(std::max(0.0, ra * ra - along * along));
  const Vec2 u = delta / d;
  const Vec2 n(-u.y(), u.x());
  out.push_back(a + along * u + h * n);
  if (h > 0.0) out.push_back(a + along * u - h * n);
}

// Whether three relay nodes of the given component masks, no two of them linked
// directly, connect every component: each component touched, and the relays' overlap
// graph (two relays adjacent when they touch a common component) connected.
bool unlinked_three(Mask a, Mask b, Mask c, Mask all) {
  if ((a | b | c) != all) return false;
  const int edges = ((a & b) != 0) + ((a & c) != 0) + ((b & c) != 0);
  return edges >= 2;
}

}  // namespace

bool find_three_relay_points(std::span<const Vec2> trackers, double range_m, std::array<Vec2, 3>& relays) {
  Vec2 p, q;
  if (find_two_relay_points(trackers, range_m, p, q)) {  // two are enough; the third sits on one
    relays = {p, q, q};
    return true;
  }
  const Coverage cov(trackers, range_m);
  const Mask all = cov.all();
  const double reach = cov.reach_m, reach2 = reach * reach;
  const double slack = range_m * kFeasibilityRelTol * 4.0;
  // The arrangement's vertices (centres, then pairwise intersections) with their
  // masks; every placement's coverage is held by one of them.
  const LinkedPairCandidates linked = linked_pair_candidates(trackers, range_m, cov);
  const std::vector<Candidate>& vertices = linked.vertices;
  // The maximal masks, one witness each.
  std::vector<Candidate> maximal;
  for (const Candidate& v : vertices) {
    const bool dominated = std::any_of(vertices.begin(), vertices.end(), [&](const Candidate& w) {
      return (w.covers | v.covers) == w.covers && w.covers != v.covers;
    });
    const bool repeated = std::any_of(maximal.begin(), maximal.end(), [&](const Candidate& w) { return w.covers == v.covers; });
    if (!dominated && !repeated) maximal.push_back(v);
  }
  // (1) No relay-relay link: each relay may as well sit on a maximal vertex.
  for (std::size_t i = 0; i < maximal.size(); ++i) {
    for (std::size_t j = i; j < maximal.size(); ++j) {
      for (std::size_t k = j; k < maximal.size(); ++k) {
        if (unlinked_three(maximal[i].covers, maximal[j].covers, maximal[k].covers, all)) {
          relays = {maximal[i].at, maximal[j].at, maximal[k].at};
          return true;
        }
      }
    }
  }
  // (2) One linked pair and a lone relay: the pair acts as one node whose coverage is
  // the union; the pairs that can be linked are the two-relay search's candidates
  // (vertices, their feet on the circles, arc points facing each other).
  const auto pair_and_lone = [&](const std::vector<Candidate>& as, const std::vector<Candidate>& bs) {
    for (const Candidate& a : as) {
      for (const Candidate& b : bs) {
        if ((a.at - b.at).squaredNorm() > reach2) continue;
        const Mask joint = a.covers | b.covers;
        for (const Candidate& r : maximal) {
          if ((joint | r.covers) == all && (joint & r.covers) != 0) {
            relays = {a.at, b.at, r.at};
            return true;
          }
        }
      }
    }
    return false;
  };
  if (pair_and_lone(vertices, vertices) || pair_and_lone(vertices, linked.feet) || pair_and_lone(linked.arcs, linked.arcs)) {
    return true;
  }
  // (3) All three linked, a chain p - q - r (a triangle is a chain too): q lies in
  // F = I_B, within R of I_A and within R of I_C (I_S: the points within R of every
  // tracker of S), a convex region bounded by arcs of the circles of radius R around
  // the trackers, 2R around the trackers and R around the arrangement's vertices (the
  // offsets of I_A's arcs and corners). F's leftmost point is where two of those
  // circles cross or a circle's leftmost point, so those are q's candidates. At a
  // candidate q, an end relay covering A exists iff I_A meets the disk (q, R), whose
  // leftmost point (or its one point, when they touch) is a vertex, a crossing of the
  // circle (q, R) with a tracker's circle, a circle's leftmost point, or a foot of q
  // on a tracker's circle: those are the ends' candidates.
  struct Circle {
    Vec2 centre;
    double radius_m;
  };
  std::vector<Circle> circles;
  for (const Vec2& t : trackers) {
    circles.push_back({t, range_m});
    circles.push_back({t, 2.0 * range_m});
  }
  for (std::size_t i = trackers.size(); i < vertices.size(); ++i) circles.push_back({vertices[i].at, range_m});
  std::vector<Vec2> middles;
  for (std::size_t i = 0; i < circles.size(); ++i) {
    middles.push_back(circles[i].centre - Vec2(circles[i].radius_m, 0.0));
    for (std::size_t j = i + 1; j < circles.size(); ++j) {
      circle_intersections(circles[i].centre, circles[i].radius_m, circles[j].centre, circles[j].radius_m, slack, middles);
    }
  }
  const double span2 = 4.0 * reach2;  // an end, within R of q, covers trackers within 2 R of q
  std::vector<Vec2> ends;
  std::vector<Candidate> end_candidates;  // the ends within R of the middle, with their coverage
  for (const Vec2& mid : middles) {
    Mask reachable = 0;
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      if ((trackers[i] - mid).squaredNorm() <= span2) reachable |= Mask{1} << cov.label[i];
    }
    if (reachable != all) continue;
    const Mask middle = cov.of(trackers, mid);
    ends.clear();
    for (const Candidate& v : vertices) {
      if ((v.at - mid).squaredNorm() <= reach2) ends.push_back(v.at);
    }
    ends.push_back(mid);
    ends.push_back(mid - Vec2(range_m, 0.0));
    for (const Vec2& t : trackers) {
      circle_intersections(mid, range_m, t, range_m, slack, ends);
      const Vec2 lm = t - Vec2(range_m, 0.0);
      if ((lm - mid).squaredNorm() <= reach2) ends.push_back(lm);
      const Vec2 d = mid - t;
      const double n = d.norm();
      if (n > range_m) ends.push_back(t + (range_m / n) * d);
    }
    end_candidates.clear();
    for (const Vec2& e : ends) {
      const Mask m = cov.of(trackers, e);
      if ((e - mid).squaredNorm() <= reach2 && m != 0) end_candidates.push_back({e, m});
    }
    for (std::size_t i = 0; i < end_candidates.size(); ++i) {
      for (std::size_t j = i; j < end_candidates.size(); ++j) {
        if ((middle | end_candidates[i].covers | end_candidates[j].covers) != all) continue;
        relays = {end_candidates[i].at, mid, end_candidates[j].at};
        return true;
      }
    }
  }
  return false;
}

RelayBoundKind relays_bound_kind(std::size_t trackers, int relays) {
  if (relays <= 2 || (relays == 3 && trackers <= kExactThreeRelayMaxTrackers)) return RelayBoundKind::kExact;
  return RelayBoundKind::kUpperBound;
}

bool relays_feasible(std::span<const Vec2> trackers, double range_m, int relays) {
  if (relays < 1) throw std::invalid_argument("relays_feasible: at least one relay");
  if (relays == 1) return multi_hop_feasible(trackers, range_m);
  Vec2 p, q;
  const bool two = find_two_relay_points(trackers, range_m, p, q);
  if (relays == 2 || two) return two;
  if (!relays_upper_bound(trackers, range_m, relays)) return false;
  if (relays_bound_kind(trackers.size(), relays) == RelayBoundKind::kUpperBound) return true;
  std::array<Vec2, 3> witness;
  return find_three_relay_points(trackers, range_m, witness);
}

bool relays_upper_bound(std::span<const Vec2> trackers, double range_m, int relays) {
  if (relays < 1) throw std::invalid_argument("relays_upper_bound: at least one relay");
  if (multi_hop_feasible(trackers, range_m)) return true;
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
