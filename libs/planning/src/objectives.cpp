#include "uavrelay/planning/objectives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uavrelay/geometry/link_probability.hpp"
#include "uavrelay/network/connectivity.hpp"

namespace uavrelay::planning {

void HorizonPrediction::validate() const {
  if (centers_m.empty() || centers_m.size() != radii_m.size()) {
    throw std::invalid_argument("horizon prediction: need F >= 1 steps of centres and radii");
  }
  const std::size_t n = centers_m.front().size();
  if (n == 0) throw std::invalid_argument("horizon prediction: no trackers");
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
  double prod = 1.0;  // eq. 23
  for (std::size_t i = 0; i < pred_->centers_m[t].size() && prod > 0.0; ++i) {
    prod *= geometry::relay_link_probability(range_m_, pred_->radii_m[t][i],
                                             (relay - pred_->centers_m[t][i]).norm());
  }
  return prod;
}

double SingleHopObjective::terminal(const Vec2& relay) const {
  double worst = 0.0;  // eq. 24
  for (const Vec2& c : pred_->centers_m.back()) worst = std::max(worst, (relay - c).norm());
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
  scratch_ = tracker_links_.front();
  const auto& last = prediction.centers_m.back();
  s1_ = furthest_tracker(last);
  s2_mean_ = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (i != s1_) s2_mean_ += last[i];
  }
  s2_mean_ = n > 1 ? Vec2(s2_mean_ / static_cast<double>(n - 1)) : last[s1_];
}

double MultiHopObjective::stage(int tau, const Vec2& relay) const {
  const auto t = static_cast<std::size_t>(tau - 1);
  Eigen::MatrixXd& m = scratch_;
  m = tracker_links_[t];  // same size every call after the first: no reallocation
  for (std::size_t i = 0; i < pred_->centers_m[t].size(); ++i) {
    const double rho = geometry::relay_link_probability(range_m_, pred_->radii_m[t][i],
                                                        (relay - pred_->centers_m[t][i]).norm());
    m(0, static_cast<Eigen::Index>(i + 1)) = rho;
    m(static_cast<Eigen::Index>(i + 1), 0) = rho;
  }
  return network::connectivity_probability(m);  // eq. 28
}

double MultiHopObjective::terminal(const Vec2& relay) const {
  const auto& last = pred_->centers_m.back();
  const double dk = (relay - last[s1_]).norm();
  if (kind_ == MultiHopTerminal::kMidpoint) {
    return -eps_ * std::max(dk, (relay - s2_mean_).norm());  // eq. 33
  }
  double dl = last.size() > 1 ? std::numeric_limits<double>::infinity() : dk;  // eq. 29
  for (std::size_t i = 0; i < last.size(); ++i) {
    if (i != s1_) dl = std::min(dl, (relay - last[i]).norm());
  }
  return -eps_ * std::max(dk, dl);
}

}  // namespace uavrelay::planning
