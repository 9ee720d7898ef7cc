#include "uavrelay/network/connectivity.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavrelay/network/disk_graph.hpp"

namespace uavrelay::network {
namespace {

// Returns true when every off-diagonal entry is exactly 0 or 1.
bool validate(const Eigen::Ref<const Eigen::MatrixXd>& p, int max_nodes) {
  if (p.rows() != p.cols()) throw std::invalid_argument("connectivity: matrix must be square");
  const auto n = p.rows();
  if (n < 1 || n > max_nodes) {
    throw std::invalid_argument("connectivity: node count must be in [1, " +
                                std::to_string(max_nodes) + "], got " + std::to_string(n));
  }
  bool binary = true;
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const double x = p(a, b);
      if (!(x >= 0.0 && x <= 1.0)) {
        throw std::invalid_argument("connectivity: p(" + std::to_string(a) + "," +
                                    std::to_string(b) + ") not in [0, 1]");
      }
      if (x != p(b, a)) {
        throw std::invalid_argument("connectivity: matrix not symmetric at (" +
                                    std::to_string(a) + "," + std::to_string(b) + ")");
      }
      binary = binary && (x == 0.0 || x == 1.0);
    }
  }
  return binary;
}

double binary_connected(const Eigen::Ref<const Eigen::MatrixXd>& p) {
  const auto n = static_cast<std::size_t>(p.rows());
  UnionFind uf(n);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (p(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) == 1.0) uf.unite(a, b);
    }
  }
  return uf.set_count() == 1 ? 1.0 : 0.0;
}

}  // namespace

double connectivity_probability(const Eigen::Ref<const Eigen::MatrixXd>& p) {
  if (validate(p, kMaxReliabilityNodes)) return binary_connected(p);
  const int n = static_cast<int>(p.rows());
  if (n == 1) return 1.0;
  // Node 0 is in every set; the other m nodes are bits of t (node k <-> bit k-1).
  const int m = n - 1;
  const std::uint32_t full = (1U << m) - 1U;
  const std::size_t sets = std::size_t{1} << m;

  // cut[b][t] = prod over a in ({0} u t) of (1 - p(a, b)), for node b = bit b.
  std::vector<double> cut(static_cast<std::size_t>(m) * sets);
  for (int b = 0; b < m; ++b) {
    double* row = cut.data() + static_cast<std::size_t>(b) * sets;
    row[0] = 1.0 - p(0, b + 1);
    for (std::uint32_t t = 1; t <= full; ++t) {
      const int low = std::countr_zero(t);
      row[t] = row[t & (t - 1U)] * (1.0 - p(low + 1, b + 1));
    }
  }

  std::vector<double> acc(sets, 0.0);  // sum of C(T) * cut(T, S\T) pushed into S
  std::vector<double> g(sets, 1.0);    // cut product of T against each subset of its complement
  for (std::uint32_t t = 0; t < full; ++t) {
    const double c = 1.0 - acc[t];  // C({0} u t): final, all proper subsets are smaller
    if (c == 0.0) continue;
    const std::uint32_t comp = full & ~t;
    for (std::uint32_t u = comp & (0U - comp); u != 0; u = (u - comp) & comp) {
      const int low = std::countr_zero(u);
      g[u] = g[u & (u - 1U)] * cut[static_cast<std::size_t>(low) * sets + t];
      acc[t | u] += c * g[u];
    }
  }
  return std::clamp(1.0 - acc[full], 0.0, 1.0);
}

BoundedConnectivity connectivity_probability_bounded(const Eigen::Ref<const Eigen::MatrixXd>& p, int max_exact_nodes) {
  if (max_exact_nodes < 2 || max_exact_nodes > kMaxReliabilityNodes) {
    throw std::invalid_argument("connectivity_probability_bounded: max_exact_nodes must be in [2, " +
                                std::to_string(kMaxReliabilityNodes) + "]");
  }
  validate(p, 64);
  const auto n = static_cast<std::size_t>(p.rows());
  BoundedConnectivity out;
  // (1) Super-nodes of the certain links; the possible links must connect the graph.
  UnionFind certain(n), possible(n);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const double x = p(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      if (x == 1.0) certain.unite(a, b);
      if (x > 0.0) possible.unite(a, b);
    }
  }
  if (possible.set_count() != 1) return out;  // 0, exactly
  std::vector<std::size_t> label(n, n);
  std::size_t m = 0;
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t root = certain.find(a);
    if (label[root] == n) label[root] = m++;
    label[a] = label[root];
  }
  // absent(A, B) = prod of (1 - p) over the links between super-nodes A and B.
  Eigen::MatrixXd absent = Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const auto A = static_cast<Eigen::Index>(label[a]), B = static_cast<Eigen::Index>(label[b]);
      if (A == B) continue;
      const double x = p(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      absent(A, B) *= 1.0 - x;
      absent(B, A) = absent(A, B);
    }
  }
  // (2) Contract the most probable link while too many super-nodes remain.
  while (absent.rows() > max_exact_nodes) {
    const Eigen::Index k = absent.rows();
    Eigen::Index ba = 0, bb = 1;
    for (Eigen::Index a = 0; a < k; ++a) {
      for (Eigen::Index b = a + 1; b < k; ++b) {
        if (absent(a, b) < absent(ba, bb)) {
          ba = a;
          bb = b;
        }
      }
    }
    out.error_bound += absent(ba, bb);
    // Merge bb into ba: the links to a third node combine; then drop bb.
    for (Eigen::Index c = 0; c < k; ++c) {
      if (c == ba || c == bb) continue;
      absent(ba, c) *= absent(bb, c);
      absent(c, ba) = absent(ba, c);
    }
    const Eigen::Index last = k - 1;
    if (bb != last) {
      absent.row(bb) = absent.row(last);
      absent.col(bb) = absent.col(last);
      absent(bb, bb) = 1.0;
    }
    absent.conservativeResize(last, last);
  }
  out.nodes_solved = static_cast<int>(absent.rows());
  Eigen::MatrixXd q = Eigen::MatrixXd::Ones(absent.rows(), absent.cols()) - absent;
  q.diagonal().setZero();
  out.value = out.nodes_solved == 1 ? 1.0 : connectivity_probability(q);
  out.error_bound = std::min(out.error_bound, out.value);
  return out;
}

double connectivity_probability_enumerate(const Eigen::Ref<const Eigen::MatrixXd>& p) {
  validate(p, 7);
  const auto n = static_cast<std::size_t>(p.rows());
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) edges.emplace_back(a, b);
  }
  double total = 0.0;
  const std::uint64_t subsets = std::uint64_t{1} << edges.size();
  for (std::uint64_t s = 0; s < subsets; ++s) {
    UnionFind uf(n);
    double prob = 1.0;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const double pe = p(static_cast<Eigen::Index>(edges[e].first),
                          static_cast<Eigen::Index>(edges[e].second));
      if ((s >> e) & 1U) {
        prob *= pe;
        uf.unite(edges[e].first, edges[e].second);
      } else {
        prob *= 1.0 - pe;
      }
    }
    if (uf.set_count() == 1) total += prob;
  }
  return total;
}

}  // namespace uavrelay::network
