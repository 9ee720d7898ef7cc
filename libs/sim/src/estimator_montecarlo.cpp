#include "uavrelay/sim/estimator_montecarlo.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "uavrelay/estimation/filter_bank.hpp"

namespace uavrelay::sim {

EstimatorMonteCarloResult run_estimator_montecarlo(const mobility::Trajectory& truth,
                                                   const EstimatorMonteCarloSettings& settings,
                                                   const std::function<void(int)>& progress) {
  if (settings.runs < 1) throw std::invalid_argument("estimator Monte Carlo: runs must be >= 1");
  const std::size_t steps = truth.steps();
  const std::size_t n = truth.trackers();
  std::vector<double> se_p(steps, 0.0), se_v(steps, 0.0), nees(steps, 0.0);
  for (int m = 0; m < settings.runs; ++m) {
    Rng rng(derive_seed(settings.seed, static_cast<std::uint64_t>(m)));
    estimation::FilterBankSettings bank_settings;
    bank_settings.model = settings.filter;
    estimation::FilterBank bank(bank_settings);
    for (std::size_t k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * truth.step_s;
      for (std::size_t i = 0; i < n; ++i) {
        const auto& x = truth.states[k][i];
        (void)bank.ingest(sense(x, truth.ids[i], t, settings.sensors, rng));
        const auto& est = bank.filter(truth.ids[i])->estimate();
        estimation::State err;
        err << est.x(0) - x.position_m.x(), est.x(1) - x.position_m.y(),
            est.x(2) - settings.sensors.altitude_m, est.x(3) - x.velocity_mps.x(),
            est.x(4) - x.velocity_mps.y(), est.x(5);
        se_p[k] += err.head<2>().squaredNorm();          // horizontal (ENU x-y)
        se_v[k] += err.segment<2>(3).squaredNorm();
        nees[k] += err.dot(est.P.llt().solve(err));
      }
    }
    if (progress) progress(m + 1);
  }
  EstimatorMonteCarloResult out;
  out.runs = settings.runs;
  out.trackers = static_cast<int>(n);
  const double count = static_cast<double>(settings.runs) * static_cast<double>(n);
  for (std::size_t k = 0; k < steps; ++k) {
    out.t_s.push_back(static_cast<double>(k) * truth.step_s);
    out.rmse_position_m.push_back(std::sqrt(se_p[k] / count));
    out.rmse_velocity_mps.push_back(std::sqrt(se_v[k] / count));
    out.mean_nees.push_back(nees[k] / count);
  }
  return out;
}

}  // namespace uavrelay::sim
