#include <boost/math/distributions/chi_squared.hpp>
#include <catch2/catch.hpp>

#include "uavrelay/sim/estimator_montecarlo.hpp"

using namespace uavrelay;

namespace {
mobility::Trajectory short_truth(int steps) {
  auto spec = mobility::published_scenario(12);
  spec.steps = steps;
  return mobility::generate_trajectory(spec);
}

// 95 % interval of the mean of `count` independent chi-square(6) NEES values.
std::pair<double, double> nees_interval(double count) {
  boost::math::chi_squared chi(6.0 * count);
  return {boost::math::quantile(chi, 0.025) / count, boost::math::quantile(chi, 0.975) / count};
}
}  // namespace

TEST_CASE("filter is consistent: mean NEES inside the 95% chi-square interval",
          "[sim][estimation][nees]") {
  const auto truth = short_truth(200);  // includes three turns (steps 64, 128, 192)
  sim::EstimatorMonteCarloSettings s;
  s.runs = 50;
  s.sensors.noise = {0.3, 3.0, 0.3};
  s.filter.noise = s.sensors.noise;  // filter noise equal to the true noise
  s.seed = 99;
  const auto r = sim::run_estimator_montecarlo(truth, s);
  const double count = static_cast<double>(r.runs * r.trackers);
  const auto [lo, hi] = nees_interval(count);
  INFO("mean NEES at the last step " << r.mean_nees.back() << " interval [" << lo << ", " << hi << "]");
  REQUIRE(r.mean_nees.back() > lo);
  REQUIRE(r.mean_nees.back() < hi);
  // The filter beats the raw GNSS error (sqrt(2) * 3 m horizontally).
  REQUIRE(r.rmse_position_m.back() < 3.0 * std::sqrt(2.0));
}

TEST_CASE("a filter that assumes 10x the true noise fails the NEES test", "[sim][estimation][nees]") {
  const auto truth = short_truth(200);
  sim::EstimatorMonteCarloSettings s;
  s.runs = 50;
  s.sensors.noise = {0.3, 3.0, 0.3};
  s.filter.noise = {3.0, 30.0, 3.0};
  const auto r = sim::run_estimator_montecarlo(truth, s);
  const auto [lo, hi] = nees_interval(static_cast<double>(r.runs * r.trackers));
  (void)hi;
  REQUIRE(r.mean_nees.back() < lo);  // pessimistic filter: errors far below its covariance
}

TEST_CASE("estimator Monte Carlo is deterministic in its seed", "[sim][estimation]") {
  const auto truth = short_truth(50);
  sim::EstimatorMonteCarloSettings s;
  s.runs = 3;
  const auto a = sim::run_estimator_montecarlo(truth, s);
  const auto b = sim::run_estimator_montecarlo(truth, s);
  REQUIRE(a.rmse_position_m == b.rmse_position_m);
  s.seed = 2;
  const auto c = sim::run_estimator_montecarlo(truth, s);
  REQUIRE(a.rmse_position_m != c.rmse_position_m);
}
