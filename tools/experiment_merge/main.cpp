// uavrelay-experiment-merge: combines the outputs of `uavrelay-experiment --shard I/N`
// (one directory per shard) into what one run of the whole grid writes: summary.csv
// and outages.csv in grid order, traces/, mcap/, table.md, provenance.csv and the
// figures. Refuses
// shards of different provenance, a missing, repeated or incomplete shard.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/cli/plot.hpp"
#include "uavrelay/sim/provenance.hpp"
#include "uavrelay/sim/report.hpp"

using namespace uavrelay;
namespace fs = std::filesystem;

namespace {

sim::ShardOutput read_shard(const fs::path& dir) {
  sim::ShardOutput s;
  s.where = dir.string();
  std::ifstream p(dir / "provenance.csv");
  if (!p) throw cli::UsageError(s.where + ": no provenance.csv (not an output of uavrelay-experiment)");
  std::string why;
  const auto prov = sim::parse_provenance(p, why);
  if (!prov) throw cli::UsageError((dir / "provenance.csv").string() + ": " + why);
  s.provenance = *prov;
  std::ifstream sum(dir / "summary.csv");
  std::string line;
  if (!sum || !std::getline(sum, line)) throw cli::UsageError(s.where + ": no summary.csv");
  if (line != sim::kSummaryHeader) {
    throw cli::UsageError((dir / "summary.csv").string() + ":1: not the summary header of this version");
  }
  for (int n = 2; std::getline(sum, line); ++n) {
    if (!sim::parse_summary_line(line)) throw cli::UsageError(fmt::format("{}:{}: not a summary row", (dir / "summary.csv").string(), n));
    s.summary_lines.push_back(line);
  }
  return s;
}

// A shard's outages.csv without its header.
std::vector<std::string> read_outages(const fs::path& dir) {
  std::ifstream f(dir / "outages.csv");
  std::string line;
  if (!f || !std::getline(f, line) || line != sim::kOutagesHeader) {
    throw cli::UsageError((dir / "outages.csv").string() + ": missing, or not the outages header of this version");
  }
  std::vector<std::string> out;
  while (std::getline(f, line)) out.push_back(line);
  return out;
}

// Copies every file of `from` into `to` (created), refusing to overwrite a file that
// differs: two shards never write the same run.
std::size_t copy_files(const fs::path& from, const fs::path& to) {
  if (!fs::is_directory(from)) return 0;
  fs::create_directories(to);
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(from)) {
    if (!e.is_regular_file() || e.path().extension() == ".part") continue;
    const fs::path dest = to / e.path().filename();
    if (fs::exists(dest)) throw cli::UsageError(fmt::format("{} is in two shards", e.path().filename().string()));
    fs::copy_file(e.path(), dest);
    ++n;
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Combine the outputs of `uavrelay-experiment --shard I/N` (one directory per shard, I = 0..N-1) into\n"
      "the outputs of one run of the whole grid: summary.csv in grid order, traces/, table.md,\n"
      "provenance.csv and the figures. Shards must have the same provenance (program, commit,\n"
      "configuration hash, seed, preset, radio) and all of their runs.",
      "uavrelay-experiment-merge"};
  std::vector<std::string> shard_dirs;
  std::string out_dir = "results/experiment";
  bool no_plots = false;
  app.add_option("shards", shard_dirs, "the shards' output directories")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", out_dir, "output directory (not one of the shards)")->capture_default_str();
  app.add_flag("--no-plots", no_plots, "skip the PNG figures");
  return cli::run_cli(app, argc, argv, [&] {
    cli::require_writable_dir("--out", out_dir);
    const fs::path out(out_dir);
    std::vector<sim::ShardOutput> shards;
    for (const auto& d : shard_dirs) {
      if (fs::exists(out) && fs::equivalent(out, d)) throw cli::UsageError("--out " + out_dir + " is one of the shards");
      shards.push_back(read_shard(d));
    }
    sim::MergedOutput merged;
    try {
      merged = sim::merge_shards(shards);
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(e.what());
    }
    if (fs::exists(out / "summary.csv")) throw cli::UsageError(out_dir + " already holds a summary.csv");
    std::size_t traces = 0;
    for (const auto& d : shard_dirs) {
      traces += copy_files(fs::path(d) / "traces", out / "traces");
      copy_files(fs::path(d) / "mcap", out / "mcap");
    }
    std::vector<sim::SummaryRow> rows;
    for (const auto& l : merged.summary_lines) rows.push_back(*sim::parse_summary_line(l));
    // Outages in grid order: each run's rows where its summary line is.
    std::map<std::string, std::vector<std::string>> outages_of;
    for (const auto& d : shard_dirs) {
      for (auto& l : read_outages(d)) outages_of[sim::run_key(l)].push_back(std::move(l));
    }
    cli::write_file_atomically(out / "outages.csv", [&](std::ostream& f) {
      f << sim::kOutagesHeader << "\n";
      for (const auto& l : merged.summary_lines) {
        for (const auto& o : outages_of[sim::run_key(l)]) f << o << "\n";
      }
    });
    cli::write_file_atomically(out / "summary.csv", [&](std::ostream& f) {
      f << sim::kSummaryHeader << "\n";
      for (const auto& l : merged.summary_lines) f << l << "\n";
    });
    cli::write_file_atomically(out / "provenance.csv", [&](std::ostream& f) { sim::write_provenance(f, merged.provenance); });
    const double step_s = std::stod(merged.provenance.step_s);
    const std::string table = sim::table_markdown(rows, step_s, merged.provenance.preset);
    cli::write_file_atomically(out / "table.md", [&](std::ostream& f) { f << table; });
    std::cout << table;
    if (!no_plots && !rows.empty()) {
      (void)cli::run_plot(argv[0], "experiment_figures.py", {out.string(), rows.front().scenario, fmt::format("{}", step_s)});
    }
    std::cerr << fmt::format("merged {} shards: {} runs, {} traces -> {}\n", shards.size(), rows.size(), traces,
                             out.string());
    return cli::kExitOk;
  });
}
