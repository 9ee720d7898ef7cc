// uavrelay-bounds: the theoretical maximum network lifetime (paper Section VI) of a
// scenario set or of a recorded flight log, per communication range.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/relay_bounds.hpp"
#include "uavrelay/cli/cli.hpp"

using namespace uavrelay;

int main(int argc, char** argv) {
  CLI::App app{
      "Maximum single-hop and multi-hop network lifetime (paper Section VI) per range.\n"
      "Without arguments: the 20 published scenarios at 50, 100, 150 and 200 km.",
      "uavrelay-bounds"};
  std::string scenario_file;
  std::string trajectory_file;
  std::vector<double> ranges_km;
  std::vector<int> scenarios;
  std::string format = "table";
  double step_s = 0.0;
  std::vector<int> relays;
  app.add_option("scenario", scenario_file, "scenario YAML file (default: the published set)")
      ->check(CLI::ExistingFile);
  app.add_option("--trajectory", trajectory_file,
                 "flight log CSV (t_s,id,x_m,y_m[,vx_mps,vy_mps]) instead of generated scenarios")
      ->check(CLI::ExistingFile);
  app.add_option("--ranges-km", ranges_km, "communication ranges in km, comma-separated")
      ->delimiter(',')
      ->check(cli::kPositive & CLI::Range(0.0, config::limits::kMaxRangeKm));
  app.add_option("--scenarios", scenarios, "published scenario ids to use (comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(1, 20));
  app.add_option("--step-s", step_s, "resampling step for --trajectory (default 2 s)")
      ->check(cli::in_range(config::limits::kMinStepS, config::limits::kMaxStepS, "s"));
  double trajectory_max_speed_mps = 0.0;
  app.add_option("--trajectory-max-speed-mps", trajectory_max_speed_mps,
                 "the fastest a flight log may fly (default: the file's scenario.max_tracker_speed_mps, else the relay's "
                 "filter bank limit, 150 m/s)")
      ->check(CLI::Range(1.0, config::limits::kMaxSpeedMps));
  app.add_option("--relays", relays,
                 "also the bound for K relays, comma-separated K >= 2 (K = 2 exact; K = 3 exact up to 16 trackers; "
                 "otherwise an upper bound, said under the table; network/relay_bounds.hpp)")
      ->delimiter(',')
      ->check(CLI::Range(2, 8));
  app.add_option("--format", format, "table (for people) or csv (for machines)")
      ->check(CLI::IsMember({"table", "csv"}));

  return cli::run_cli(app, argc, argv, [&] {
    config::ScenarioConfig cfg =
        scenario_file.empty() ? config::ScenarioConfig{} : config::load_scenario(scenario_file);
    if (!trajectory_file.empty()) {
      cfg.source = config::TrajectorySource::kFlightLog;
      cfg.flight_log_path = trajectory_file;
    }
    if (step_s > 0.0 && cfg.source != config::TrajectorySource::kFlightLog) {
      throw CLI::ValidationError("--step-s", "resamples a flight log (--trajectory, or a scenario file's flight_log); "
                                             "generated scenarios keep their own step_s");
    }
    if (step_s > 0.0) cfg.step_s = step_s;
    if (trajectory_max_speed_mps > 0.0) cfg.max_tracker_speed_mps = trajectory_max_speed_mps;
    if (!scenarios.empty()) {
      if (cfg.source != config::TrajectorySource::kPublished) {
        throw CLI::ValidationError("--scenarios", "applies to the published scenario set only");
      }
      cfg.published = scenarios;
    }
    if (!ranges_km.empty()) {
      cfg.ranges_m.clear();
      for (double r : ranges_km) cfg.ranges_m.push_back(r * 1000.0);
    }
    const std::vector<mobility::Trajectory> trajs = config::build_trajectories(cfg);
    const bool several = trajs.size() > 1;

    struct Row {
      std::string scenario;
      double range_m;
      network::LifetimeBound b;
      double step_s;
      std::vector<long> relays_feasible_steps;  ///< per --relays K
    };
    std::vector<Row> rows;
    for (std::size_t s = 0; s < trajs.size(); ++s) {
      const auto positions = trajs[s].positions();
      for (double r : cfg.ranges_m) {
        rows.push_back({trajs[s].name, r, network::lifetime_bound(positions, r), trajs[s].step_s, {}});
        for (int k : relays) rows.back().relays_feasible_steps.push_back(network::relays_feasible_steps(positions, r, k));
      }
      if (cli::stderr_is_tty()) {
        std::cerr << fmt::format("\rscenario {}/{}", s + 1, trajs.size()) << std::flush;
      }
    }
    if (cli::stderr_is_tty()) std::cerr << "\r" << std::string(30, ' ') << "\r";

    if (format == "csv") {
      std::cout << (several ? "scenario," : "")
                << "range_m,steps,single_hop_feasible_steps,multi_hop_feasible_steps";
      for (int k : relays) std::cout << fmt::format(",relays{}_feasible_steps", k);
      std::cout << "\n";
      for (const Row& row : rows) {
        if (several) std::cout << row.scenario << ",";
        std::cout << fmt::format("{},{},{},{}", row.range_m, row.b.steps, row.b.single_hop_feasible_steps,
                                 row.b.multi_hop_feasible_steps);
        for (long n : row.relays_feasible_steps) std::cout << "," << n;
        std::cout << "\n";
      }
      return cli::kExitOk;
    }
    std::cout << fmt::format("Maximum network lifetime (paper Section VI), {} scenario(s)", trajs.size())
              << (several ? ", mean over scenarios" : "") << "\n\n";
    std::cout << fmt::format("{:>9}  {:>7}  {:>10} {:>8} {:>7}  {:>10} {:>8} {:>7}", "range_km",
                             "steps", "single_st", "min", "%run", "multi_st", "min", "%run");
    for (int k : relays) std::cout << fmt::format("  {:>10} {:>7}", fmt::format("K={}_st", k), "%run");
    std::cout << "\n";
    for (double r : cfg.ranges_m) {
      double steps = 0, single = 0, multi = 0, minutes_per_step = 0;
      std::vector<double> with_relays(relays.size(), 0.0);
      int n = 0;
      for (const Row& row : rows) {
        if (row.range_m != r) continue;
        steps += static_cast<double>(row.b.steps);
        single += static_cast<double>(row.b.single_hop_feasible_steps);
        multi += static_cast<double>(row.b.multi_hop_feasible_steps);
        for (std::size_t k = 0; k < relays.size(); ++k) with_relays[k] += static_cast<double>(row.relays_feasible_steps[k]);
        minutes_per_step = row.step_s / 60.0;
        ++n;
      }
      steps /= n;
      single /= n;
      multi /= n;
      std::cout << fmt::format("{:>9g}  {:>7.0f}  {:>10.1f} {:>8.1f} {:>6.1f}%  {:>10.1f} {:>8.1f} {:>6.1f}%",
                               r / 1000.0, steps, single, single * minutes_per_step,
                               100.0 * single / steps, multi, multi * minutes_per_step,
                               100.0 * multi / steps);
      for (double k : with_relays) std::cout << fmt::format("  {:>10.1f} {:>6.1f}%", k / n, 100.0 * k / n / steps);
      std::cout << "\n";
    }
    std::size_t trackers = 0;
    for (const auto& t : trajs) trackers = std::max(trackers, t.trackers());
    for (int k : relays) {
      std::cout << fmt::format("\nK={}: {}", k,
                               network::relays_bound_kind(trackers, k) == network::RelayBoundKind::kExact
                                   ? "exact"
                                   : "an upper bound (feasible may be optimistic, infeasible is certain)");
    }
    if (!relays.empty()) std::cout << "\n";
    return cli::kExitOk;
  });
}
