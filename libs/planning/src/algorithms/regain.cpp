// Ours, for radios that lose trackers (issue #12, docs/planner-regain.md): "regain" is
// the bridge planner with the uncertainty of the trackers the relay no longer hears.
//  - Stage (eq. 28): each tracker's radius is r_i(tau) = max(k |v_i|, 2 sigma_i(tau)),
//    sigma_i the filter's position standard deviation propagated to t + tau (the
//    paper's fixed k |v| is the floor, so a tracker heard every step plans as in
//    bridge). A lost tracker's disk grows with the time since it was heard, so the
//    stage sees a chance to reach it again before its estimate would be reached.
//  - Mayer: bridge's minimax distance to the weakest cut, with a lost tracker (not
//    heard for more than kLostAfterS) anchored at its horizon-end prediction instead
//    of the 600 s look-ahead: the look-ahead extrapolates a velocity the tracker may no
//    longer fly, the horizon prediction is where the filter expects it now.
// Without the covariance tables (the `paper` preset's averaged estimates) it is bridge.
// This is one file: the registry (algorithms.hpp) needs nothing else.
#include <algorithm>
#include <limits>

#include "uavrelay/planning/algorithms.hpp"

using namespace uavrelay::planning;

namespace {

/// A tracker not heard for longer than this is lost (5 steps of the paper's 2 s).
constexpr double kLostAfterS = 10.0;
/// The disk of the uniform model that stands for a Gaussian position: radius 2 sigma
/// (86 % of a 2-D Gaussian's mass).
constexpr double kSigmas = 2.0;

class RegainObjective final : public Objective {
 public:
  std::string_view name() const override { return "regain"; }
  void prepare(const HorizonPrediction& prediction, double range_m) override {
    prediction.validate();
    planned_ = prediction;
    const std::size_t n = prediction.centers_m.front().size();
    if (!prediction.position_sigma_m.empty()) {
      for (std::size_t t = 0; t < planned_.radii_m.size(); ++t) {
        for (std::size_t i = 0; i < n; ++i) {
          planned_.radii_m[t][i] = std::max(planned_.radii_m[t][i], kSigmas * prediction.position_sigma_m[t][i]);
        }
      }
    }
    if (!prediction.sample_age_s.empty()) {
      if (planned_.lookahead_centers_m.empty()) planned_.lookahead_centers_m = prediction.centers_m.back();
      for (std::size_t i = 0; i < n; ++i) {
        if (prediction.sample_age_s[i] > kLostAfterS) planned_.lookahead_centers_m[i] = prediction.centers_m.back()[i];
      }
    }
    bridge_.prepare(planned_, range_m);
  }
  double stage(int tau, const Vec2& relay_m) const override { return bridge_.stage(tau, relay_m); }
  double terminal(const Vec2& relay_m) const override { return bridge_.terminal(relay_m); }
  double terminal_bound(const Vec2& relay_m, double reach_m) const override {
    return bridge_.terminal_bound(relay_m, reach_m);
  }

 private:
  HorizonPrediction planned_;  ///< the prediction as planned: grown radii, lost trackers' anchors
  BridgeObjective bridge_;
};

}  // namespace

UAVRELAY_ALGORITHM(regain) {
  AlgorithmEntry e;
  e.info.name = "regain";
  e.info.summary =
      "ours, for lossy radios: bridge with covariance-grown radii and lost trackers anchored where the filter expects them";
  e.info.order = 60;
  e.info.multi_hop = true;
  e.info.lookahead = true;
  e.info.covariance = true;
  e.make = [](const PlannerSettings&) { return std::make_unique<ObjectivePlanner>(std::make_unique<RegainObjective>()); };
  return e;
}
