// uavrelay-experiment: runs a grid of scenarios x ranges x algorithms x horizons in
// process (the same step functions as the DDS services) and writes summary.csv, one
// trace per run, table.md and the paper's figures.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/core/format.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/sim/provenance.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/sim/run.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/cli/plot.hpp"
#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/viewing/recording.hpp"
#include "uavrelay/build_info/build_info.hpp"

#include "uavrelay/cli/digest.hpp"

using namespace uavrelay;
namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Job {
  std::size_t trajectory;
  double range_m;
  sim::Algorithm algorithm;
  int horizon;
};

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string format_duration(double s) {
  const auto total = static_cast<long>(s + 0.5);
  return total >= 3600 ? fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60)
                       : fmt::format("{}m{:02}s", total / 60, total % 60);
}

// Progress on stderr: a redrawn bar on a terminal, a line per 10 % otherwise.
class Progress {
 public:
  Progress(std::size_t total, bool tty) : total_(total), tty_(tty), start_(now_s()) {}
  void done_one() {
    const std::size_t d = ++done_;
    const double el = now_s() - start_;
    const double eta = d > 0 ? el * static_cast<double>(total_ - d) / static_cast<double>(d) : 0.0;
    const int pct = static_cast<int>(100 * d / std::max<std::size_t>(1, total_));
    if (tty_) {
      const int w = 30, filled = pct * w / 100;
      std::cerr << fmt::format("\r[{}{}] {}/{} runs {:3d}% elapsed {} ETA {}   ", std::string(filled, '#'),
                               std::string(w - filled, '.'), d, total_, pct, format_duration(el),
                               format_duration(eta))
                << std::flush;
    } else if (pct / 10 > last_decile_ || d == total_) {
      last_decile_ = pct / 10;
      std::cerr << fmt::format("progress: {}/{} runs ({}%), elapsed {}, ETA {}\n", d, total_, pct,
                               format_duration(el), format_duration(eta));
    }
  }
  void finish() const {
    if (tty_) std::cerr << "\n";
  }

 private:
  std::size_t total_;
  bool tty_;
  double start_;
  std::size_t done_ = 0;
  int last_decile_ = 0;
};


// Provenance: the hash covers the bytes of every file read (experiment, scenario
// file, flight log) and the effective grid, preset, radio, seed and steps; not --out,
// --jobs, --shard, --no-plots or --mcap*, which change no number. The whole grid's
// (the shard fields are the caller's).
sim::Provenance provenance_of(const config::ExperimentConfig& x, const std::vector<mobility::Trajectory>& trajs,
                              const std::vector<Job>& grid, int steps, double step_s, const std::string& radio_name,
                              bool scenario_seed_given) {
  sim::Provenance prov;
  prov.program = "uavrelay-experiment";
  prov.version = std::string(build_info::version());
  prov.commit = std::string(build_info::commit());
  std::string h = "uavrelay-experiment provenance 1\n" + cli::config_files_text("experiment", x.file, x.scenario);
  h += fmt::format("preset {} radio {} seed {} steps {} step_s {}\n", config::to_string(x.preset), radio_name, x.seed,
                   steps, format_number(step_s));
  if (x.scenario.relays > 1) {  // (one relay: the hash as before)
    h += fmt::format("relays {} coordination {}\n", x.scenario.relays, sim::to_string(x.scenario.coordination));
  }
  if (scenario_seed_given) h += fmt::format("scenario seed {}\n", x.scenario.seed);  // (the file's own: the hash as before)
  for (const Job& j : grid) {
    h += fmt::format("{} {} {} {}\n", trajs[j.trajectory].name, format_number(j.range_m), sim::to_string(j.algorithm),
                     j.horizon);
  }
  prov.config_sha256 = cli::sha256_hex(h);
  prov.seed = std::to_string(x.seed);
  prov.preset = std::string(config::to_string(x.preset));
  prov.radio = radio_name;
  prov.step_s = format_number(step_s);
  if (x.scenario.relays > 1) prov.relays = fmt::format("{} {}", x.scenario.relays, sim::to_string(x.scenario.coordination));
  prov.runs = grid.size();
  return prov;
}

// --shard I/N: which share of the grid this run does.
sim::ShardId parse_shard(const std::string& text) {
  const auto id = sim::parse_shard(text);
  if (!id) throw CLI::ValidationError("--shard", "'" + text + "' is not I/N with 0 <= I < N (for example 0/4)");
  if (id->count > 100000) throw CLI::ValidationError("--shard", "'" + text + "': at most 100000 shards");
  return *id;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Run a grid of relay experiments in process and write summary.csv, traces/, table.md and\n"
      "figures (paper Fig. 4-7) to --out. Without arguments: the paper's grid\n"
      "(configs/experiments/paper.yaml).",
      "uavrelay-experiment"};
  std::string config_file = cli::default_data_file("configs/experiments/paper.yaml", argv[0]);
  std::string out_dir = "results/experiment";
  bool viewer_mcap = false;
  std::vector<double> mcap_origin;
  std::string trajectory_file;
  std::string preset;
  std::string radio_model;
  int relays = 0;  // 0: the file's relay.count
  std::string coordination;
  std::vector<std::string> scenarios, algorithms;
  std::vector<double> ranges_km;
  std::vector<int> horizons;
  int jobs = 0, steps = 0;
  bool no_plots = false;
  std::string shard_text = "0/1";
  app.add_option("config", config_file, "experiment YAML file")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output directory")->capture_default_str();
  app.add_option("--jobs", jobs, "parallel runs (default: the file's experiment.jobs)")->check(CLI::Range(1, config::limits::kMaxJobs));
  app.add_option("--scenarios", scenarios, "scenario ids to run (comma-separated; published: 1..20)")
      ->delimiter(',');
  app.add_option("--ranges-km", ranges_km, "communication ranges in km (comma-separated)")
      ->delimiter(',')
      ->check(cli::kPositive)
      ->check(CLI::Range(0.0, config::limits::kMaxRangeKm));
  app.add_option("--algorithms", algorithms, "algorithms (comma-separated): " + [] {
    std::string s;
    for (const auto& a : sim::algorithm_names()) s += (s.empty() ? "" : ", ") + a;
    return s;
  }())->delimiter(',')->check(CLI::IsMember(sim::algorithm_names()));
  app.add_option("--horizons", horizons, "planning horizons F in steps (comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(1, config::limits::kMaxHorizon));
  app.add_option("--trajectory", trajectory_file, "one recorded flight log CSV instead of the scenarios")
      ->check(CLI::ExistingFile);
  double trajectory_max_speed_mps = 0.0;
  app.add_option("--trajectory-max-speed-mps", trajectory_max_speed_mps,
                 "the fastest a flight log may fly (default: the file's scenario.max_tracker_speed_mps, else the relay's "
                 "filter bank limit, 150 m/s); raises the bank's speed limit with it")
      ->check(CLI::Range(1.0, config::limits::kMaxSpeedMps));
  app.add_option("--preset", preset, "information model: online (default) or paper")
      ->check(CLI::IsMember({"online", "paper"}));
  app.add_option("--radio", radio_model,
                 "which telemetry reaches the relay (online preset): ideal (every sample, the paper's grid), "
                 "disk (a path of links within R), fading (log-distance, shadowing); parameters: network.radio")
      ->check(CLI::IsMember({"ideal", "disk", "fading"}));
  app.add_option("--relays", relays,
                 "K relays, each planning for itself on the others' announced plans (relay.count; online preset, any "
                 "radio; docs/architecture.md, \"Several relays\")")
      ->check(CLI::Range(1, config::limits::kMaxRelays));
  app.add_option("--coordination", coordination,
                 "sequential (each relay on the others' plans) or joint (the centralised reference, two relays; relay.coordination)")
      ->check(CLI::IsMember({"sequential", "joint"}));
  long long scenario_seed = -1;
  app.add_option("--scenario-seed", scenario_seed,
                 "draw the generated scenarios with this seed instead of the scenario file's scenario.seed (another draw by "
                 "the same rules; recorded in provenance.csv's hash)")
      ->check(CLI::Range(0LL, std::numeric_limits<long long>::max()));
  app.add_option("--steps", steps, "truncate every run to its first N steps (quick looks)")->check(CLI::Range(1LL, config::limits::kMaxSteps));
  app.add_flag("--no-plots", no_plots, "skip the PNG figures");
  app.add_option("--shard", shard_text,
                 "I/N: run only every N-th run of the grid from run I (a cluster's array job; combine the N "
                 "outputs with uavrelay-experiment-merge)")
      ->capture_default_str();
  auto* mcap_flag = app.add_flag("--mcap", viewer_mcap,
               "also write each run's viewer recording, mcap/<run>.viewer.mcap (Foxglove's 3D panel; choose the run with "
               "--scenarios, --ranges-km, --algorithms, --horizons; docs/viewing.md)");
  app.add_option("--mcap-origin", mcap_origin, "LAT,LON[,ALT]: place the viewer recording on the globe (Foxglove's Map panel)")
      ->expected(2, 3)
      ->delimiter(',')
      ->needs(mcap_flag);
  std::string mcap_compression = "zstd";
  app.add_option("--mcap-compression", mcap_compression, "the viewer recordings' chunk compression (docs/viewing.md)")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}))
      ->capture_default_str()
      ->needs(mcap_flag);
  std::string mcap_start;
  app.add_option("--mcap-start-utc", mcap_start,
                 "the date of the recordings' step 0, ISO 8601 UTC (2026-12-22T10:30:00Z): log times are it plus mission "
                 "time; give it for byte-identical files (default: when this command started)")
      ->needs(mcap_flag);

  return cli::run_cli(app, argc, argv, [&] {
    // Lists are sets: an empty item ("1,,2") or a repeat is a usage error, not a rerun.
    cli::require_no_empty_items(argc, argv, {"--scenarios", "--algorithms", "--horizons", "--ranges-km"});
    cli::require_set("--scenarios", scenarios);
    cli::require_set("--algorithms", algorithms);
    cli::require_set("--horizons", horizons);
    cli::require_set("--ranges-km", ranges_km);
    const sim::ShardId shard = parse_shard(shard_text);
    // The recordings' options, before anything is written.
    std::uint64_t mcap_start_ns = 0;
    if (!mcap_start.empty()) {
      const auto ns = mcap::parse_utc_ns(mcap_start);
      if (!ns || *ns == 0) throw CLI::ValidationError("--mcap-start-utc", "an ISO 8601 UTC time after 1970, as 2026-12-22T10:30:00Z");
      mcap_start_ns = *ns;
    } else {
      mcap_start_ns = static_cast<std::uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    }
    if (!mcap_origin.empty() && (std::abs(mcap_origin[0]) > 85.0 || std::abs(mcap_origin[1]) > 180.0 ||
                                 (mcap_origin.size() > 2 && std::abs(mcap_origin[2]) > config::limits::kMaxAltitudeM))) {
      throw CLI::ValidationError("--mcap-origin", "latitude within +-85 (as mission.origin), longitude within +-180 degrees, "
                                                  "altitude within +-100 km");
    }
    config::ExperimentConfig x = config::load_experiment(config_file);
    cli::require_writable_dir("--out", out_dir);
    if (!trajectory_file.empty()) {
      x.scenario.source = config::TrajectorySource::kFlightLog;
      x.scenario.flight_log_path = trajectory_file;
    }
    if (trajectory_max_speed_mps > 0.0) x.scenario.max_tracker_speed_mps = trajectory_max_speed_mps;
    if (!ranges_km.empty()) {
      x.scenario.ranges_m.clear();
      for (double r : ranges_km) x.scenario.ranges_m.push_back(r * 1000.0);
    }
    if (!algorithms.empty()) {  // names checked by CLI11 against sim::algorithm_names()
      x.algorithms.clear();
      for (const auto& a : algorithms) x.algorithms.push_back(*sim::parse_algorithm(a));
    }
    if (!horizons.empty()) x.horizons = horizons;
    if (!preset.empty()) x.preset = *config::parse_preset(preset);  // checked by CLI11
    if (!radio_model.empty()) x.scenario.radio.kind = *radio::parse_radio_kind(radio_model);  // checked by CLI11
    if (x.preset == config::Preset::kPaper && x.scenario.radio.kind != radio::RadioKind::kIdeal) {
      throw cli::UsageError("the radio model (" + std::string(radio::to_string(x.scenario.radio.kind)) +
                            ") applies to the online preset; the paper preset has every estimate at every step");
    }
    if (relays > 0) x.scenario.relays = relays;
    if (scenario_seed >= 0) x.scenario.seed = static_cast<std::uint64_t>(scenario_seed);
    if (!coordination.empty()) {
      x.scenario.coordination = coordination == "joint" ? sim::Coordination::kJoint : sim::Coordination::kSequential;
    }
    if (x.scenario.relays > 1 && x.preset == config::Preset::kPaper) {
      throw cli::UsageError(fmt::format("{} relays fly the online preset only (the paper preset flies one relay)", x.scenario.relays));
    }
    if (x.scenario.coordination == sim::Coordination::kJoint && x.scenario.relays != 2) {
      throw cli::UsageError("--coordination joint plans exactly two relays (--relays 2)");
    }
    if (!coordination.empty() && x.scenario.relays < 2) {
      throw CLI::ValidationError("--coordination", "means nothing with one relay (give --relays 2 or more, or relay.count)");
    }
    if (jobs > 0) x.jobs = jobs;
    if (steps > 0) x.scenario.steps = steps;

    std::vector<mobility::Trajectory> trajs = config::build_trajectories(x.scenario);
    for (auto& t : trajs) {
      if (steps > 0 && t.states.size() > static_cast<std::size_t>(steps)) t.states.resize(static_cast<std::size_t>(steps));
    }
    // Sensor noise is seeded by a scenario's place in the file, not in --scenarios,
    // so a run does not depend on which other scenarios run with it.
    std::vector<std::size_t> ordinal(trajs.size());
    for (std::size_t i = 0; i < ordinal.size(); ++i) ordinal[i] = i;
    if (!scenarios.empty()) {
      std::vector<mobility::Trajectory> keep;
      std::vector<std::size_t> keep_ordinal;
      for (const auto& id : scenarios) {
        const auto it = std::find_if(trajs.begin(), trajs.end(), [&](const auto& t) { return t.name == id; });
        if (it == trajs.end()) {
          std::string have;
          for (const auto& t : trajs) have += (have.empty() ? "" : ", ") + t.name;
          throw CLI::ValidationError("--scenarios", "no scenario '" + id + "' (have: " + have + ")");
        }
        keep_ordinal.push_back(ordinal[static_cast<std::size_t>(it - trajs.begin())]);
        keep.push_back(*it);
      }
      trajs = std::move(keep);
      ordinal = std::move(keep_ordinal);
    }
    const bool paper = x.preset == config::Preset::kPaper;
    // What the flags chose (--algorithms, --trajectory) fits every scenario, before any run.
    for (const auto& t : trajs) {
      for (const auto& a : x.algorithms) {
        if (const auto why = config::algorithm_fits(a, t.ids.size(), x.scenario.relays)) {
          throw cli::UsageError("scenario " + t.name + ": " + *why);
        }
      }
    }

    std::vector<Job> grid;
    for (std::size_t s = 0; s < trajs.size(); ++s) {
      for (double r : x.scenario.ranges_m) {
        for (const auto& a : x.algorithms) {
          for (int h : x.horizons) grid.push_back({s, r, a, h});
        }
      }
    }
    const double step_s = trajs.empty() ? x.scenario.step_s : trajs.front().step_s;
    const std::string radio_name(radio::to_string(x.scenario.radio.kind));
    sim::Provenance prov = provenance_of(x, trajs, grid, steps, step_s, radio_name, scenario_seed >= 0);
    // Trace names carry what makes a run different from the paper's: its radio, and K relays.
    const std::string trace_tag = sim::trace_tag(radio_name, x.scenario.relays, x.scenario.coordination);
    prov.shard_index = shard.index;
    prov.shard_count = shard.count;
    if (shard.count > 1) {
      std::vector<Job> mine;
      for (std::size_t g = 0; g < grid.size(); ++g) {
        if (sim::in_shard(g, shard.index, shard.count)) mine.push_back(grid[g]);
      }
      grid = std::move(mine);
    }

    const fs::path out(out_dir);
    fs::create_directories(out / "traces");
    cli::write_file_atomically(out / "provenance.csv", [&](std::ostream& f) { sim::write_provenance(f, prov); });
    if (viewer_mcap) {
      fs::create_directories(out / "mcap");
      if (grid.size() > 20) std::cerr << fmt::format("note: --mcap writes {} viewer recordings (about 14 kB per step each)\n", grid.size());
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const bool tty = cli::stderr_is_tty();
    std::cerr << fmt::format("uavrelay-experiment: {} runs ({} scenario(s) x {} range(s) x {} algorithm(s) x {} "
                             "horizon(s)), preset {}, radio {}, {} relay(s){}, {} job(s) -> {}\n",
                             prov.runs, trajs.size(), x.scenario.ranges_m.size(), x.algorithms.size(),
                             x.horizons.size(), config::to_string(x.preset), radio_name, x.scenario.relays,
                             x.scenario.relays > 1 ? fmt::format(" ({})", sim::to_string(x.scenario.coordination)) : "",
                             x.jobs, out.string());
    if (shard.count > 1) {
      std::cerr << fmt::format("shard {}/{}: {} of the {} runs\n", shard.index, shard.count, grid.size(), prov.runs);
    }

    // The paper preset's averaged estimates: once per scenario, in parallel.
    std::vector<sim::AveragedEstimates> averaged(paper ? trajs.size() : 0);
    auto parallel = [&](std::size_t n, const std::function<void(std::size_t)>& body) {
      std::atomic<std::size_t> next{0};
      std::vector<std::thread> pool;
      std::exception_ptr failure;
      std::mutex failure_mutex;
      for (int j = 0; j < x.jobs; ++j) {
        pool.emplace_back([&] {
          for (std::size_t i; !g_stop.load() && (i = next++) < n;) {
            try {
              body(i);
            } catch (...) {
              const std::lock_guard lock(failure_mutex);
              if (!failure) failure = std::current_exception();
              g_stop.store(true);
            }
          }
        });
      }
      for (auto& t : pool) t.join();
      if (failure) std::rethrow_exception(failure);
    };
    if (paper) {
      std::cerr << fmt::format("averaging {} filter runs per scenario (paper preset: the authors' noise)\n",
                               x.paper_estimate_runs);
      sim::SensorSettings sensors = x.scenario.sensors;
      sensors.noise = sim::kAuthorsSensorNoise;
      estimation::KalmanModel filter = x.scenario.filter;
      filter.noise = sim::kAuthorsFilterNoise;
      std::vector<char> needed(trajs.size(), 0);
      for (const Job& j : grid) needed[j.trajectory] = 1;
      parallel(trajs.size(), [&](std::size_t s) {
        if (needed[s] == 0) return;  // not in this shard
        averaged[s] = sim::averaged_estimates(trajs[s], sensors, filter, x.paper_estimate_runs,
                                              sim::scenario_seed(x.seed, ordinal[s]));
      });
    }

    const fs::path summary_path = out / "summary.csv";
    std::ofstream summary(summary_path);
    summary << sim::kSummaryHeader << "\n" << std::flush;
    std::mutex mutex;
    std::vector<std::optional<sim::SummaryRow>> rows(grid.size());
    std::vector<std::vector<sim::Outage>> outages(grid.size());
    Progress progress(grid.size(), tty);
    parallel(grid.size(), [&](std::size_t g) {
      const Job& job = grid[g];
      const auto& truth = trajs[job.trajectory];
      const sim::RelaySettings rs =
          config::relay_settings(x.scenario, job.algorithm, job.horizon, job.range_m, truth.step_s);
      sim::RunResult run;
      if (paper) {
        run = sim::run_paper(truth, averaged[job.trajectory], rs, now_s, &g_stop);
      } else {
        const sim::RunSettings settings = config::run_settings(x.scenario, job.algorithm, job.horizon, job.range_m,
                                                               truth.step_s, x.seed, ordinal[job.trajectory]);
        run = sim::run_online(truth, settings, now_s, &g_stop);
      }
      if (run.interrupted) return;  // partial runs are not recorded
      sim::SummaryRow row{truth.name, job.range_m, std::string(sim::to_string(job.algorithm)), job.horizon,
                            sim::summarize(run)};
      const fs::path trace = out / "traces" / sim::trace_name(row, trace_tag);
      cli::write_file_atomically(trace, [&](std::ostream& f) { sim::write_trace(f, run, truth.trackers()); });
      if (viewer_mcap) {
        const fs::path name = fs::path(sim::trace_name(row, trace_tag)).replace_extension(".viewer.mcap");
        const fs::path file = out / "mcap" / name;
        cli::write_file_atomically(file, [&](std::ostream& f) {
          std::optional<autopilot::LocalProjection> globe;
          if (!mcap_origin.empty()) globe.emplace(autopilot::Geodetic{mcap_origin[0], mcap_origin[1], mcap_origin.size() > 2 ? mcap_origin[2] : 0.0});
          viewing::MissionInfo info;
          info.roster = truth.ids;
          info.relays = static_cast<std::size_t>(x.scenario.relays);
          info.range_m = job.range_m;
          info.step_s = truth.step_s;
          info.steps = static_cast<std::int64_t>(run.rows.size());
          info.uncertainty_k_s = rs.uncertainty_k_s;
          info.scenario = truth.name;
          info.algorithm = std::string(sim::to_string(job.algorithm));
          info.horizon = job.horizon;
          if (globe) info.origin = globe->reference();
          info.up_m = x.scenario.sensors.altitude_m;
          viewing::ViewerWriter w(f, globe, x.scenario.sensors.altitude_m, "uavrelay-experiment", mcap_start_ns,
                                  *mcap::parse_compression(mcap_compression), info);
          for (const auto& r : run.rows) w.step(viewing::step_view(r, truth.ids, job.range_m));
          w.close();
        }, true);
      }
      const std::lock_guard lock(mutex);
      summary << sim::summary_line(row) << "\n" << std::flush;
      outages[g] = sim::find_outages(run);
      rows[g] = std::move(row);
      progress.done_one();
    });
    progress.finish();
    summary.close();

    std::vector<sim::SummaryRow> done;
    for (auto& r : rows) {
      if (r) done.push_back(*r);
    }
    // The finished runs' outages, in grid order (also when interrupted, like summary.csv).
    cli::write_file_atomically(out / "outages.csv", [&](std::ostream& f) {
      f << sim::kOutagesHeader << "\n";
      for (std::size_t g = 0; g < grid.size(); ++g) {
        if (!rows[g]) continue;
        for (const sim::Outage& o : outages[g]) f << sim::outage_line(*rows[g], o) << "\n";
      }
    });
    if (g_stop.load()) {
      std::cerr << fmt::format("interrupted: {} of {} runs are in {}\n", done.size(), grid.size(),
                               summary_path.string());
      return 130;
    }
    // Rewritten in grid order, so the file does not depend on --jobs.
    cli::write_file_atomically(summary_path, [&](std::ostream& f) {
      f << sim::kSummaryHeader << "\n";
      for (const auto& r : done) f << sim::summary_line(r) << "\n";
    });
    if (shard.count > 1) {  // a share of a grid: its table and figures are the merge's
      std::cerr << fmt::format("wrote {} and {}/traces (shard {}/{}; uavrelay-experiment-merge combines the {} shards)\n",
                               summary_path.string(), out.string(), shard.index, shard.count, shard.count);
      return cli::kExitOk;
    }
    const std::string table = sim::table_markdown(done, step_s, std::string(config::to_string(x.preset)));
    cli::write_file_atomically(out / "table.md", [&](std::ostream& f) { f << table; });
    std::cout << table;
    if (!no_plots) {
      const std::string fig4_scenario = trajs.empty() ? "" : trajs.front().name;
      (void)cli::run_plot(argv[0], "experiment_figures.py",
                            {out.string(), fig4_scenario, fmt::format("{}", step_s)});
    }
    std::cerr << fmt::format("wrote {}, {}/traces, {}/table.md\n", summary_path.string(), out.string(), out.string());
    return cli::kExitOk;
  });
}
