// uavrelay-estimator: Monte Carlo evaluation of the tracker Kalman filter, the
// paper's Fig. 3 (RMSE of position and velocity over time, M runs of 5120 steps).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/sim/estimator_montecarlo.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/plot.hpp"

using namespace uavrelay;

int main(int argc, char** argv) {
  CLI::App app{
      "Monte Carlo of the tracker Kalman filter (paper Fig. 3): RMSE of position and\n"
      "velocity per step over M runs, written as CSV and PNG, with steady-state figures.",
      "uavrelay-estimator"};
  std::string scenario_file;
  int scenario = 1;
  int runs = 100;
  int steps = 0;
  std::string out_dir = "out/estimator";
  std::string preset = "paper-text";
  std::uint64_t seed = 1;
  bool plot = true;
  app.add_option("scenario", scenario_file, "scenario YAML file (default: published set)")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario-index", scenario, "which scenario of the file (1-based)")
      ->check(CLI::Range(1, config::limits::kMaxRandomScenarios));
  app.add_option("--runs", runs, "Monte Carlo runs M")->check(CLI::Range(1, config::limits::kMaxEstimateRuns));
  app.add_option("--steps", steps, "steps per run (default: the scenario's, 5120)")
      ->check(CLI::Range(1LL, config::limits::kMaxSteps));
  app.add_option("--seed", seed, "Monte Carlo seed");
  app.add_option("--out", out_dir, "output directory")->capture_default_str()->check(cli::kNonEmpty);
  app.add_option("--preset", preset,
                 "noise: paper-text (true = assumed = 3 m, 0.3 m/s, 0.3 m/s^2), authors (the\n"
                 "authors' code: true 3 m, 0.015 m/s, 0.075 m/s^2; filter assumes 10x), config\n"
                 "(sensor_noise and filter_noise of the scenario file)")
      ->check(CLI::IsMember({"paper-text", "authors", "config"}));
  app.add_flag("!--no-plot", plot, "skip the PNG");

  return cli::run_cli(app, argc, argv, [&] {
    config::ScenarioConfig cfg =
        scenario_file.empty() ? config::ScenarioConfig{} : config::load_scenario(scenario_file);
    cli::require_writable_dir("--out", out_dir);
    if (steps > 0) cfg.steps = steps;
    if (cfg.source == config::TrajectorySource::kPublished) {
      if (scenario > static_cast<int>(cfg.published.size())) {
        throw CLI::ValidationError("--scenario-index", "the file has fewer scenarios");
      }
      cfg.published = {cfg.published[static_cast<std::size_t>(scenario - 1)]};
    }
    const auto trajs = config::build_trajectories(cfg);
    const std::size_t pick = cfg.source == config::TrajectorySource::kPublished ? 0 : static_cast<std::size_t>(scenario - 1);
    if (pick >= trajs.size()) {
      throw CLI::ValidationError("--scenario-index", "the file has " + std::to_string(trajs.size()) + " scenario(s)");
    }
    const auto& truth = trajs[pick];

    sim::EstimatorMonteCarloSettings s;
    s.runs = runs;
    s.seed = seed;
    s.sensors = cfg.sensors;
    s.filter = cfg.filter;
    if (preset == "paper-text") {
      s.sensors.noise = {0.3, 3.0, 0.3};
      s.filter.noise = s.sensors.noise;
    } else if (preset == "authors") {
      s.sensors.noise = sim::kAuthorsSensorNoise;
      s.filter.noise = sim::kAuthorsFilterNoise;
    }
    const bool tty = cli::stderr_is_tty();
    const auto result = sim::run_estimator_montecarlo(truth, s, [&](int done) {
      if (tty) std::cerr << fmt::format("\rrun {}/{}", done, runs) << std::flush;
    });
    if (tty) std::cerr << "\r" << std::string(20, ' ') << "\r";

    std::filesystem::create_directories(out_dir);
    const auto csv = (std::filesystem::path(out_dir) / "estimator_rmse.csv").string();
    {
      std::ofstream f(csv);
      f << "step,t_s,rmse_position_m,rmse_velocity_mps,mean_nees\n";
      for (std::size_t k = 0; k < result.t_s.size(); ++k) {
        f << fmt::format("{},{},{},{},{}\n", k, result.t_s[k], result.rmse_position_m[k],
                         result.rmse_velocity_mps[k], result.mean_nees[k]);
      }
    }
    // Steady state: the mean over the second half of the run.
    const std::size_t half = result.t_s.size() / 2;
    const auto tail_mean = [&](const std::vector<double>& v) {
      return std::accumulate(v.begin() + static_cast<long>(half), v.end(), 0.0) /
             static_cast<double>(v.size() - half);
    };
    const double pos = tail_mean(result.rmse_position_m);
    const double vel = tail_mean(result.rmse_velocity_mps);
    std::cout << fmt::format("scenario {}, {} runs x {} steps, {} trackers, preset {}\n", truth.name,
                             runs, truth.steps(), truth.trackers(), preset);
    std::cout << fmt::format("steady-state RMSE (second half): position {:.3f} m, velocity {:.4f} m/s "
                             "({:.4f} m/step)\n", pos, vel, vel * truth.step_s);
    std::cout << fmt::format("mean NEES (second half): {:.3f} (6 for a consistent filter)\n",
                             tail_mean(result.mean_nees));
    std::cout << "paper (Fig. 3): position ~2 m, velocity < 0.03\n";
    std::cout << "wrote " << csv << "\n";
    if (plot) {
      const auto png = (std::filesystem::path(out_dir) / "estimator_rmse.png").string();
      if (cli::run_plot(argv[0], "estimator_rmse.py", {csv, png})) std::cout << "wrote " << png << "\n";
    }
    return cli::kExitOk;
  });
}
