// uavrelay-handover: the handover grid (issue #35, item 5). Two relays fly each
// scenario and range; relay 1 dies at each of the given steps. For every death the
// grid counts the steps after it in which the network is connected: with the survivor
// flying on (the fleet as run_online flies it, dies_at_step), with the reference (the
// same planner as one relay from the survivor's state, filters and samples in flight
// at the death: sim::run_alone_from), with both relays alive, and with one relay all
// along. A survivor that re-plans for the new fleet at once is its reference.
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/sim/run.hpp"

using namespace uavrelay;

namespace {

long connected_from(const sim::RunResult& r, std::size_t first_row) {
  long n = 0;
  for (std::size_t k = first_row; k < r.rows.size(); ++k) n += r.rows[k].score.graph_connected ? 1 : 0;
  return n;
}

struct Row {
  std::string scenario;
  double range_m = 0.0;
  int death = 0;
  long after = 0;      ///< steps after the death (the death's step included)
  long survivor = 0;   ///< connected steps among them: the survivor
  long reference = 0;  ///< ... the reference (one relay from the survivor's state)
  long both = 0;       ///< ... both relays alive
  long lone = 0;       ///< ... one relay all along
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The handover grid: two relays, relay 1 dies at each given step; connected steps after the death for the survivor, "
      "its reference (one relay from the survivor's state), both relays and one relay all along.\n"
      "Without arguments: the eight-tracker set (configs/scenarios/eight-trackers.yaml) at 50, 100 and 150 km, deaths at "
      "steps 500, 1500 and 2500, bridge at F = 2.",
      "uavrelay-handover"};
  std::string scenario_file = cli::default_data_file("configs/scenarios/eight-trackers.yaml", argv[0]);
  std::vector<double> ranges_km{50.0, 100.0, 150.0};
  std::vector<int> deaths{500, 1500, 2500};
  std::string algorithm_name = "bridge";
  int horizon = 2;
  std::uint64_t seed = 1;
  std::string radio_name;
  std::string format = "table";
  long long steps = 0;
  app.add_option("scenario", scenario_file, "scenario YAML file (default: the eight-tracker set)");
  app.add_option("--ranges-km", ranges_km, "communication ranges in km, comma-separated (default 50,100,150)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  app.add_option("--deaths", deaths, "steps at which relay 1 dies, comma-separated (default 500,1500,2500)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  app.add_option("--algorithm", algorithm_name, "the relays' planner (default bridge)");
  app.add_option("--horizon", horizon, "planning horizon F in steps (default 2)")->check(CLI::Range(1, 8));
  app.add_option("--seed", seed, "sensor noise seed (default 1)");
  app.add_option("--radio", radio_name, "ideal, disk or fading (default: the scenario file's network.radio)")
      ->check(CLI::IsMember({"ideal", "disk", "fading"}));
  app.add_option("--steps", steps, "fly only the first N steps of each scenario (quick looks)")
      ->check(CLI::Range(2LL, config::limits::kMaxSteps));
  app.add_option("--format", format, "table (for people) or csv (for machines)")->check(CLI::IsMember({"table", "csv"}));

  return cli::run_cli(app, argc, argv, [&] {
    config::ScenarioConfig cfg = config::load_scenario(scenario_file);
    const auto algorithm = sim::parse_algorithm(algorithm_name);
    if (!algorithm) throw CLI::ValidationError("--algorithm", "'" + algorithm_name + "' is not a registered algorithm");
    if (!radio_name.empty()) cfg.radio.kind = *radio::parse_radio_kind(radio_name);
    cfg.relays = 2;
    if (steps > 0) cfg.steps = static_cast<int>(steps);
    const std::vector<mobility::Trajectory> trajs = config::build_trajectories(cfg);
    for (int d : deaths) {
      for (const auto& t : trajs) {
        if (static_cast<std::size_t>(d) >= t.steps()) {
          throw cli::UsageError(fmt::format("--deaths: step {} is not before the end of scenario {} ({} steps)", d, t.name, t.steps()));
        }
      }
    }
    std::vector<Row> rows;
    const std::size_t total = trajs.size() * ranges_km.size();
    std::size_t done = 0;
    for (std::size_t s = 0; s < trajs.size(); ++s) {
      const auto& truth = trajs[s];
      for (double km : ranges_km) {
        const double range_m = km * 1000.0;
        sim::RunSettings both = config::run_settings(cfg, *algorithm, horizon, range_m, truth.step_s, seed, s);
        sim::RunSettings lone = both;
        lone.fleet.relays = 1;
        const sim::RunResult r_both = sim::run_online(truth, both), r_lone = sim::run_online(truth, lone);
        for (int d : deaths) {
          sim::RunSettings dies = both;
          dies.fleet.dies_at_step[1] = d;
          const auto from = static_cast<std::size_t>(d);
          const sim::RunResult r_dies = sim::run_online(truth, dies);
          const sim::RunResult r_ref = sim::run_alone_from(truth, dies, 1, from);
          rows.push_back({truth.name, range_m, d, static_cast<long>(truth.steps() - from), connected_from(r_dies, from),
                          connected_from(r_ref, 0), connected_from(r_both, from), connected_from(r_lone, from)});
        }
        ++done;
        if (cli::stderr_is_tty()) std::cerr << fmt::format("\rscenario x range {}/{}", done, total) << std::flush;
      }
    }
    if (cli::stderr_is_tty()) std::cerr << "\r" << std::string(40, ' ') << "\r";

    if (format == "csv") {
      std::cout << "scenario,range_m,death_step,steps_after,survivor_connected_steps,reference_connected_steps,"
                   "both_connected_steps,lone_connected_steps\n";
      for (const Row& r : rows) {
        std::cout << fmt::format("{},{:g},{},{},{},{},{},{}\n", r.scenario, r.range_m, r.death, r.after, r.survivor, r.reference,
                                 r.both, r.lone);
      }
      return cli::kExitOk;
    }
    std::cout << fmt::format("Handover: {} scenario(s), relay 1 of 2 dies; connected steps after the death, summed over "
                             "scenarios and deaths ({} F = {})\n\n",
                             trajs.size(), algorithm_name, horizon);
    std::cout << fmt::format("{:>9}  {:>8}  {:>9} {:>10} {:>7}  {:>9}  {:>9}\n", "range_km", "after", "survivor", "reference",
                             "ratio", "both", "lone");
    Row total_row;
    for (std::size_t n = 0; n < ranges_km.size(); ++n) {
      const double km = ranges_km[n];
      Row sum;
      for (const Row& r : rows) {
        if (r.range_m != km * 1000.0) continue;
        sum.after += r.after;
        sum.survivor += r.survivor;
        sum.reference += r.reference;
        sum.both += r.both;
        sum.lone += r.lone;
      }
      total_row.after += sum.after;
      total_row.survivor += sum.survivor;
      total_row.reference += sum.reference;
      total_row.both += sum.both;
      total_row.lone += sum.lone;
      const auto ratio = [](long a, long b) { return b > 0 ? fmt::format("{:.3f}", static_cast<double>(a) / static_cast<double>(b)) : std::string("-"); };
      std::cout << fmt::format("{:>9g}  {:>8}  {:>9} {:>10} {:>7}  {:>9}  {:>9}\n", km, sum.after, sum.survivor, sum.reference,
                               ratio(sum.survivor, sum.reference), sum.both, sum.lone);
      if (n + 1 == ranges_km.size()) {
        std::cout << fmt::format("{:>9}  {:>8}  {:>9} {:>10} {:>7}  {:>9}  {:>9}\n", "all", total_row.after, total_row.survivor,
                                 total_row.reference, ratio(total_row.survivor, total_row.reference), total_row.both, total_row.lone);
      }
    }
    return cli::kExitOk;
  });
}
