#include "uavrelay/planning/objectives.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uavrelay/geometry/link_probability.hpp"
#include "uavrelay/network/connectivity.hpp"
#include "uavrelay/network/disk_graph.hpp"

namespace uavrelay::planning {

void add_certain_nodes(HorizonPrediction& prediction, const std::vector<std::vector<Vec2>>& nodes_m) {
  const std::size_t F = prediction.centers_m.size();
  for (const auto& node : nodes_m) {
    if (node.empty()) throw std::invalid_argument("add_certain_nodes: a relay without positions");
    for (std::size_t t = 0; t < F; ++t) {
      prediction.centers_m[t].push_back(node[std::min(t, node.size() - 1)]);
      prediction.radii_m[t].push_back(0.0);
      if (!prediction.position_sigma_m.empty()) prediction.position_sigma_m[t].push_back(0.0);
    }
    if (!prediction.sample_age_s.empty()) prediction.sample_age_s.push_back(0.0);
    if (!prediction.lookahead_centers_m.empty()) prediction.lookahead_centers_m.push_back(node[std::min(F, node.size()) - 1]);
  }
}

void HorizonPrediction::validate() const {
  if (centers_m.empty() || centers_m.size() != radii_m.size()) {
    throw std::invalid_argument("horizon prediction: need F >= 1 steps of centres and radii");
  }
  const std::size_t n = centers_m.front().size();
  if (n == 0) throw std::invalid_argument("horizon prediction: no trackers");
  if (!lookahead_centers_m.empty() && lookahead_centers_m.size() != n) {
    throw std::invalid_argument("horizon prediction: look-ahead centres need every tracker");
  }
  for (const Vec2& c : lookahead_centers_m) {
    if (!c.allFinite()) throw std::invalid_argument("horizon prediction: non-finite look-ahead centre");
  }
  const auto bad_value = [](double v) { return !(v >= 0.0) || !std::isfinite(v); };
  if (!position_sigma_m.empty()) {
    if (position_sigma_m.size() != centers_m.size()) throw std::invalid_argument("horizon prediction: sigma needs every step");
    for (const auto& row : position_sigma_m) {
      if (row.size() != n || std::any_of(row.begin(), row.end(), bad_value)) {
        throw std::invalid_argument("horizon prediction: sigma needs every tracker, finite and >= 0");
      }
    }
  }
  if (!sample_age_s.empty() && (sample_age_s.size() != n || std::any_of(sample_age_s.begin(), sample_age_s.end(), bad_value))) {
    throw std::invalid_argument("horizon prediction: sample ages need every tracker, finite and >= 0");
  }
  for (std::size_t t = 0; t < centers_m.size(); ++t) {
    if (centers_m[t].size() != n || radii_m[t].size() != n) {
      throw std::invalid_argument("horizon prediction: every step needs all trackers");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!centers_m[t][i].allFinite() || !(radii_m[t][i] >= 0.0) || !std::isfinite(radii_m[t][i])) {
        throw std::invalid_argument("horizon prediction: non-finite centre or bad radius");
      }
    }
  }
}

double largest_sigma_m(const Eigen::Matrix2d& c) {
  const double mean = 0.5 * (c(0, 0) + c(1, 1));
  const double half_diff = 0.5 * (c(0, 0) - c(1, 1));
  const double off = 0.5 * (c(0, 1) + c(1, 0));
  return std::sqrt(std::max(0.0, mean + std::hypot(half_diff, off)));
}

std::size_t furthest_tracker(const std::vector<Vec2>& c) {
  std::size_t best = 0;
  double best_nn = -1.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    double nn = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < c.size(); ++j) {
      if (j != i) nn = std::min(nn, (c[i] - c[j]).norm());
    }
    if (c.size() == 1) nn = 0.0;
    if (nn > best_nn) {  // strict: ties go to the lowest index
      best_nn = nn;
      best = i;
    }
  }
  return best;
}

Vec2 center_of_mass(const std::vector<Vec2>& c) {
  if (c.empty()) throw std::invalid_argument("center_of_mass: no trackers");
  Vec2 sum = Vec2::Zero();
  for (const Vec2& p : c) sum += p;
  return sum / static_cast<double>(c.size());
}

void SingleHopObjective::prepare(const HorizonPrediction& prediction, double range_m) {
  prediction.validate();
  pred_ = &prediction;
  range_m_ = range_m;
}

double SingleHopObjective::stage(int tau, const Vec2& relay) const {
  const auto t = static_cast<std::size_t>(tau - 1);
  double acc = 1.0;  // eq. 23 (product) or the authors' minimum
  for (std::size_t i = 0; i < pred_->centers_m[t].size() && acc > 0.0; ++i) {
    const double rho = geometry::relay_link_probability(range_m_, pred_->radii_m[t][i],
                                                        (relay - pred_->centers_m[t][i]).norm());
    acc = aggregation_ == SingleHopAggregation::kProduct ? acc * rho : std::min(acc, rho);
  }
  return acc;
}

namespace {
// Distances can shrink by at most reach_m: d(q, c) >= d(p, c) - reach_m.
double lower_distance(const Vec2& p, const Vec2& c, double reach_m) {
  return std::max(0.0, (p - c).norm() - reach_m);
}
}  // namespace

double SingleHopObjective::terminal_bound(const Vec2& relay, double reach_m) const {
  double worst = 0.0;
  for (const Vec2& c : pred_->centers_m.back()) worst = std::max(worst, lower_distance(relay, c, reach_m));
  return -eps_ * worst;
}

double SingleHopObjective::terminal(const Vec2& relay) const { return distance_term(pred_->centers_m.size() - 1, relay); }

double SingleHopObjective::distance_term(std::size_t t, const Vec2& relay) const {
  double worst = 0.0;  // eq. 24
  for (const Vec2& c : pred_->centers_m[t]) worst = std::max(worst, (relay - c).norm());
  return -eps_ * worst;
}

void MultiHopObjective::prepare(const HorizonPrediction& prediction, double range_m) {
  prediction.validate();
  pred_ = &prediction;
  range_m_ = range_m;
  const std::size_t n = prediction.centers_m.front().size();
  tracker_links_.assign(prediction.centers_m.size(), Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n + 1),
                                                                           static_cast<Eigen::Index>(n + 1)));
  // Tracker-tracker links depend only on the predictions: once per step (eq. 27).
  for (std::size_t t = 0; t < prediction.centers_m.size(); ++t) {
    auto& m = tracker_links_[t];
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double p = geometry::tracker_link_probability(range_m, prediction.centers_m[t][i],
                                                            prediction.radii_m[t][i],
                                                            prediction.centers_m[t][j],
                                                            prediction.radii_m[t][j]);
        m(static_cast<Eigen::Index>(i + 1), static_cast<Eigen::Index>(j + 1)) = p;
        m(static_cast<Eigen::Index>(j + 1), static_cast<Eigen::Index>(i + 1)) = p;
      }
    }
  }
  // 0/1 links (the common case: r of a few hundred metres, R of tens of km) let
  // stage() answer with a bit-mask search instead of the reliability sum.
  binary_links_.assign(prediction.centers_m.size(), 0);
  adjacency_.assign(prediction.centers_m.size(), std::vector<std::uint32_t>(n, 0));
  for (std::size_t t = 0; t < prediction.centers_m.size(); ++t) {
    bool binary = n + 1 <= 32;
    for (std::size_t i = 0; i < n && binary; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j) continue;
        const double p = tracker_links_[t](static_cast<Eigen::Index>(i + 1), static_cast<Eigen::Index>(j + 1));
        if (p != 0.0 && p != 1.0) {
          binary = false;
          break;
        }
        if (p == 1.0) adjacency_[t][i] |= std::uint32_t{1} << j;
      }
    }
    binary_links_[t] = binary ? 1 : 0;
  }
  scratch_ = tracker_links_.front();
  s1_.assign(prediction.centers_m.size(), 0);
  s2_mean_.assign(prediction.centers_m.size(), Vec2::Zero());
  for (std::size_t t = 0; t < prediction.centers_m.size(); ++t) {
    const auto& at = prediction.centers_m[t];
    s1_[t] = furthest_tracker(at);
    for (std::size_t i = 0; i < n; ++i) {
      if (i != s1_[t]) s2_mean_[t] += at[i];
    }
    s2_mean_[t] = n > 1 ? Vec2(s2_mean_[t] / static_cast<double>(n - 1)) : at[s1_[t]];
  }
}

double MultiHopObjective::stage(int tau, const Vec2& relay) const {
  const auto t = static_cast<std::size_t>(tau - 1);
  const std::size_t n = pred_->centers_m[t].size();
  if (binary_links_[t] != 0) {
    // Relay links first; if they are 0/1 too, the graph is certain: search it.
    std::uint32_t relay_adj = 0;
    bool binary = true;
    for (std::size_t i = 0; i < n && binary; ++i) {
      const double rho = geometry::relay_link_probability(range_m_, pred_->radii_m[t][i],
                                                          (relay - pred_->centers_m[t][i]).norm());
      if (rho == 1.0) {
        relay_adj |= std::uint32_t{1} << i;
      } else if (rho != 0.0) {
        binary = false;
      }
    }
    if (binary) {
      const std::uint32_t all = n == 32 ? ~std::uint32_t{0} : (std::uint32_t{1} << n) - 1U;
      std::uint32_t reached = relay_adj, frontier = relay_adj;
      while (frontier != 0) {
        const int i = std::countr_zero(frontier);
        frontier &= frontier - 1U;
        const std::uint32_t fresh = adjacency_[t][static_cast<std::size_t>(i)] & ~reached;
        reached |= fresh;
        frontier |= fresh;
      }
      return reached == all ? 1.0 : 0.0;
    }
  }
  Eigen::MatrixXd& m = scratch_;
  m = tracker_links_[t];  // same size every call after the first: no reallocation
  for (std::size_t i = 0; i < pred_->centers_m[t].size(); ++i) {
    const double rho = geometry::relay_link_probability(range_m_, pred_->radii_m[t][i],
                                                        (relay - pred_->centers_m[t][i]).norm());
    m(0, static_cast<Eigen::Index>(i + 1)) = rho;
    m(static_cast<Eigen::Index>(i + 1), 0) = rho;
  }
  // eq. 28. Many nodes (several relays, large fleets): exact after contracting the
  // certain links, bounded beyond kExactSuperNodes super-nodes (an overestimate by at
  // most the bound; network::connectivity_probability_bounded). Small graphs: the direct
  // recurrence, bit for bit as before.
  if (m.rows() >= kContractFromNodes) return network::connectivity_probability_bounded(m, kExactSuperNodes).value;
  return network::connectivity_probability(m);
}

double MultiHopObjective::terminal(const Vec2& relay) const { return distance_term(pred_->centers_m.size() - 1, relay); }

double MultiHopObjective::distance_term(std::size_t t, const Vec2& relay) const {
  const auto& at = pred_->centers_m[t];
  const std::size_t s1 = s1_[t];
  const double dk = (relay - at[s1]).norm();
  if (kind_ == MultiHopTerminal::kMidpoint) {
    return -eps_ * std::max(dk, (relay - s2_mean_[t]).norm());  // eq. 33
  }
  double dl = at.size() > 1 ? std::numeric_limits<double>::infinity() : dk;  // eq. 29
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (i != s1) dl = std::min(dl, (relay - at[i]).norm());
  }
  return -eps_ * std::max(dk, dl);
}

double MultiHopObjective::terminal_bound(const Vec2& relay, double reach_m) const {
  const auto& last = pred_->centers_m.back();
  const std::size_t s1 = s1_.back();
  const double dk = lower_distance(relay, last[s1], reach_m);
  if (kind_ == MultiHopTerminal::kMidpoint) {
    return -eps_ * std::max(dk, lower_distance(relay, s2_mean_.back(), reach_m));
  }
  double dl = last.size() > 1 ? std::numeric_limits<double>::infinity() : dk;
  for (std::size_t i = 0; i < last.size(); ++i) {
    if (i != s1) dl = std::min(dl, lower_distance(relay, last[i], reach_m));
  }
  return -eps_ * std::max(dk, dl);
}

}  // namespace uavrelay::planning

namespace uavrelay::planning {

std::vector<int> weakest_cut_groups(const std::vector<Vec2>& c, double range_m) {
  const std::size_t n = c.size();
  std::vector<int> labels = network::disk_graph_components(c, range_m);
  int count = 0;
  for (int l : labels) count = std::max(count, l + 1);
  if (count != 1 || n < 2) return labels;
  // Connected: Prim's minimum spanning tree, then cut its longest edge (ties: the first found).
  std::vector<std::size_t> parent(n, 0);
  std::vector<double> key(n, std::numeric_limits<double>::infinity());
  std::vector<char> in(n, 0);
  key.assign(1, 0.0);  // the root (index 0) first; others start at infinity
  key.resize(n, std::numeric_limits<double>::infinity());
  std::size_t cut_child = 0;
  double cut_len = -1.0;
  for (std::size_t it = 0; it < n; ++it) {
    std::size_t u = n;
    for (std::size_t v = 0; v < n; ++v) {
      if (!in[v] && (u == n || key[v] < key[u])) u = v;
    }
    in[u] = 1;
    if (u != 0 && key[u] > cut_len) {
      cut_len = key[u];
      cut_child = u;
    }
    for (std::size_t v = 0; v < n; ++v) {
      const double d = (c[u] - c[v]).norm();
      if (!in[v] && d < key[v]) {
        key[v] = d;
        parent[v] = u;
      }
    }
  }
  // Side of the cut: the subtree below cut_child.
  std::vector<int> side(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    std::size_t w = v;
    while (w != 0 && w != cut_child) w = parent[w];
    side[v] = w == cut_child ? 1 : 0;
  }
  return side;
}

void BridgeObjective::prepare(const HorizonPrediction& prediction, double range_m) {
  stage_.prepare(prediction, range_m);
  anchor_ = prediction.lookahead_centers_m.empty() ? prediction.centers_m.back()
                                                   : prediction.lookahead_centers_m;
  // Several relays: the others' last planned positions are anchors too, so the cut is
  // that of the graph they are part of (a relay can extend another's chain across a gap).
  group_ = weakest_cut_groups(anchor_, range_m);
  group_count_ = 0;
  for (int g : group_) group_count_ = std::max(group_count_, g + 1);
  nearest_.assign(static_cast<std::size_t>(group_count_), 0.0);
}

double BridgeObjective::terminal(const Vec2& relay) const { return terminal_bound(relay, 0.0); }

double BridgeObjective::terminal_bound(const Vec2& relay, double reach_m) const {
  std::fill(nearest_.begin(), nearest_.end(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < anchor_.size(); ++i) {
    double& d = nearest_[static_cast<std::size_t>(group_[i])];
    d = std::min(d, (relay - anchor_[i]).norm());
  }
  double worst = 0.0;
  for (double d : nearest_) worst = std::max(worst, d - reach_m);
  return -eps_ * worst;
}

}  // namespace uavrelay::planning
