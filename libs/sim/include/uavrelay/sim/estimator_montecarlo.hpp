#pragma once
// Monte Carlo evaluation of the tracker estimator (the paper's Fig. 3): M runs of
// the filter bank over one trajectory with fresh sensor noise per run; RMSE of
// position and velocity and the mean normalised estimation error squared (NEES)
// per step, over all runs and trackers.
#include <cstdint>
#include <functional>
#include <vector>

#include "uavrelay/estimation/kalman.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/sim/sensors.hpp"

namespace uavrelay::sim {

struct EstimatorMonteCarloSettings {
  int runs = 100;                   ///< M
  SensorSettings sensors;           ///< true noise
  estimation::KalmanModel filter;   ///< the noise the filter assumes
  std::uint64_t seed = 1;           ///< run m draws from derive_seed(seed, m)
};

struct EstimatorMonteCarloResult {
  std::vector<double> t_s;
  std::vector<double> rmse_position_m;    ///< over runs and trackers, horizontal (x-y) error
  std::vector<double> rmse_velocity_mps;  ///< over runs and trackers, horizontal (x-y) error
  std::vector<double> mean_nees;          ///< mean over runs and trackers of e^T P^-1 e (6 dof)
  int runs = 0;
  int trackers = 0;
};

/// Runs the Monte Carlo. `progress(done_runs)` is called after every run when set.
[[nodiscard]] EstimatorMonteCarloResult run_estimator_montecarlo(
    const mobility::Trajectory& truth, const EstimatorMonteCarloSettings& settings,
    const std::function<void(int)>& progress = {});

}  // namespace uavrelay::sim
