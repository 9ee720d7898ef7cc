// uavrelay-experiment as a person runs it: outputs, their consistency, determinism,
// Ctrl-C, errors.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_tool.hpp"
#include "temp_file.hpp"
#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/disk_graph.hpp"

using Catch::Contains;
namespace fs = std::filesystem;

extern char** environ;

namespace {
using Run = uavrelay::test::ToolRun;
Run run(const std::string& args) { return uavrelay::test::run_tool("uavrelay-experiment " + args); }
fs::path out_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("uavrelay-exp-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}
std::string config() { return std::string(UAVRELAY_SOURCE_DIR) + "/configs/experiments/paper.yaml"; }

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  const std::vector<std::string> header = uavrelay::test::split_csv(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> row;
    std::size_t i = 0;
    for (std::string c; std::getline(ls, c, ','); ++i) row[header.at(i)] = c;
    REQUIRE(i == header.size());
    rows.push_back(row);
  }
  return rows;
}
using uavrelay::test::slurp;
}  // namespace

TEST_CASE("experiment: summary, traces and table agree with a recomputation", "[tools][experiment]") {
  const auto dir = out_dir("grid");
  const Run r = run(config() + " --scenarios 2,13 --ranges-km 25 --algorithms center-of-mass,single-hop,hybrid,bridge"
                    " --horizons 1,2 --steps 700 --jobs 2 --no-plots --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  std::ifstream sf(dir / "summary.csv");
  std::string header;
  std::getline(sf, header);
  REQUIRE(header ==
          "scenario,range_m,algorithm,horizon,steps,star_connected_steps,graph_connected_steps,star_feasible_steps,"
          "graph_feasible_steps,plan_ms_median,plan_ms_max,incomplete_steps,outages,regained_outages,reconnect_steps,"
          "plans_missed,status,trace_schema");
  const auto rows = read_csv(dir / "summary.csv");
  REQUIRE(rows.size() == 2 * 1 * 4 * 2);
  const auto outage_rows = read_csv(dir / "outages.csv");
  std::size_t next_outage = 0;  // outages.csv is in grid order, like summary.csv
  long regained_somewhere = 0;
  REQUIRE(rows.front().at("scenario") == "2");  // grid order
  long connected_somewhere = 0, lost_somewhere = 0;
  for (const auto& s : rows) {
    const fs::path trace = dir / "traces" / (s.at("scenario") + "_25_" + s.at("algorithm") + "_F" + s.at("horizon") + ".csv");
    REQUIRE(fs::exists(trace));
    const auto t = read_csv(trace);
    REQUIRE(t.size() == 700);
    REQUIRE(t.front().count("tracker3_y_m") == 1);
    REQUIRE(t.front().count("est3_x_m") == 1);
    long star = 0, graph = 0, star_f = 0, graph_f = 0;
    // Outages recomputed from the trace's graph_connected column: maximal runs of 0.
    struct Seen {
      long first, steps, feasible;
      bool regained;
    };
    std::vector<Seen> seen;
    bool in_outage = false;
    for (const auto& row : t) {
      if (row.at("graph_connected") == "0") {
        if (!in_outage) seen.push_back({std::stol(row.at("step")), 0, 0, false});
        in_outage = true;
        ++seen.back().steps;
        seen.back().feasible += row.at("graph_feasible") == "1";
      } else {
        if (in_outage) seen.back().regained = true;
        in_outage = false;
      }
    }
    long regained = 0, reconnect = 0;
    for (const Seen& o : seen) {
      INFO("outage from step " << o.first);
      REQUIRE(next_outage < outage_rows.size());
      const auto& row = outage_rows[next_outage++];
      REQUIRE(row.at("scenario") == s.at("scenario"));
      REQUIRE(row.at("algorithm") == s.at("algorithm"));
      REQUIRE(row.at("horizon") == s.at("horizon"));
      REQUIRE(std::stol(row.at("first_step")) == o.first);
      REQUIRE(std::stol(row.at("steps")) == o.steps);
      REQUIRE(std::stol(row.at("feasible_steps")) == o.feasible);
      REQUIRE(row.at("regained") == (o.regained ? "1" : "0"));
      regained += o.regained;
      reconnect += o.regained ? o.steps : 0;
    }
    REQUIRE(std::stol(s.at("outages")) == static_cast<long>(seen.size()));
    REQUIRE(std::stol(s.at("regained_outages")) == regained);
    REQUIRE(std::stol(s.at("reconnect_steps")) == reconnect);
    regained_somewhere += regained;
    for (const auto& row : t) {
      // Recompute every flag from the positions in the trace.
      const Eigen::Vector2d relay(std::stod(row.at("relay_x_m")), std::stod(row.at("relay_y_m")));
      std::vector<Eigen::Vector2d> trk, all{relay};
      for (int i = 1; i <= 3; ++i) {
        trk.emplace_back(std::stod(row.at("tracker" + std::to_string(i) + "_x_m")),
                         std::stod(row.at("tracker" + std::to_string(i) + "_y_m")));
        all.push_back(trk.back());
      }
      bool st = true;
      for (const auto& p : trk) st = st && (p - relay).norm() <= 25000.0;
      const bool gr = uavrelay::network::disk_graph_connected(all, 25000.0);
      REQUIRE(row.at("star_connected") == (st ? "1" : "0"));
      REQUIRE(row.at("graph_connected") == (gr ? "1" : "0"));
      REQUIRE(row.at("graph_feasible") == (gr || uavrelay::network::multi_hop_feasible(trk, 25000.0) ? "1" : "0"));
      REQUIRE(row.at("star_feasible") == (st || uavrelay::network::single_hop_feasible(trk, 25000.0) ? "1" : "0"));
      star += row.at("star_connected") == "1";
      graph += row.at("graph_connected") == "1";
      star_f += row.at("star_feasible") == "1";
      graph_f += row.at("graph_feasible") == "1";
      if (s.at("algorithm") == "center-of-mass") {  // the baseline sits at the centroid of the estimates
        double ex = 0, ey = 0;
        for (int i = 1; i <= 3; ++i) {
          ex += std::stod(row.at("est" + std::to_string(i) + "_x_m")) / 3;
          ey += std::stod(row.at("est" + std::to_string(i) + "_y_m")) / 3;
        }
        REQUIRE(std::abs(ex - relay.x()) < 0.002);  // 1 mm rounding per column
        REQUIRE(std::abs(ey - relay.y()) < 0.002);
      }
    }
    REQUIRE(std::stol(s.at("steps")) == 700);
    REQUIRE(std::stol(s.at("star_connected_steps")) == star);
    REQUIRE(std::stol(s.at("graph_connected_steps")) == graph);
    REQUIRE(std::stol(s.at("star_feasible_steps")) == star_f);
    REQUIRE(std::stol(s.at("graph_feasible_steps")) == graph_f);
    connected_somewhere += graph > 0;
    lost_somewhere += graph < 700;
  }
  REQUIRE(connected_somewhere > 0);
  REQUIRE(lost_somewhere > 0);  // 25 km and 700 steps span the loss of the network
  REQUIRE(next_outage == outage_rows.size());  // no outage row without its run
  REQUIRE(regained_somewhere > 0);
  const std::string table = slurp(dir / "table.md");
  REQUIRE_THAT(table, Contains("## R = 25 km"));
  REQUIRE_THAT(table, Contains("| bridge |"));
  REQUIRE_THAT(table, Contains("Maximum lifetime"));
}

TEST_CASE("experiment: same seed gives the same traces and --jobs does not change the output", "[tools][experiment]") {
  const auto a = out_dir("det-a"), b = out_dir("det-b");
  const std::string args = config() + " --scenarios 5 --ranges-km 50 --algorithms hybrid,nearest-point --horizons 2"
                                      " --steps 300 --no-plots --out ";
  REQUIRE(run(args + a.string() + " --jobs 1").code == 0);
  REQUIRE(run(args + b.string() + " --jobs 2").code == 0);
  for (const char* f : {"traces/5_50_hybrid_F2.csv", "traces/5_50_nearest-point_F2.csv"}) {
    REQUIRE(slurp(a / f).size() > 1000);
    REQUIRE(slurp(a / f) == slurp(b / f));
  }
  const auto ra = read_csv(a / "summary.csv"), rb = read_csv(b / "summary.csv");
  REQUIRE(ra.size() == rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    REQUIRE(ra[i].at("graph_connected_steps") == rb[i].at("graph_connected_steps"));
    REQUIRE(ra[i].at("algorithm") == rb[i].at("algorithm"));
  }
}

TEST_CASE("experiment: shards merged give the whole grid's outputs, and shards of another grid are refused",
          "[tools][experiment]") {
  const std::string args = config() + " --scenarios 1,2 --ranges-km 10,100 --algorithms hybrid,center-of-mass"
                                      " --horizons 1 --steps 200 --no-plots";
  const auto whole = out_dir("shard-whole");
  REQUIRE(run(args + " --out " + whole.string()).code == 0);
  std::vector<fs::path> shards;
  std::string dirs;
  for (int i = 0; i < 3; ++i) {
    std::string name = "shard-";
    name += std::to_string(i);
    shards.push_back(out_dir(name));
    std::string shard = " --shard ";
    shard += std::to_string(i);
    const Run r = run(args + shard + "/3 --out " + shards.back().string());
    INFO(r.out);
    REQUIRE(r.code == 0);
    REQUIRE_FALSE(fs::exists(shards.back() / "table.md"));  // a share's table would mislead: the merge writes it
    dirs += ' ';
    dirs += shards.back().string();
  }
  REQUIRE(read_csv(shards[0] / "summary.csv").size() == 3);  // runs 0, 3, 6 of 8
  REQUIRE(read_csv(shards[2] / "summary.csv").size() == 2);
  const auto merged = out_dir("shard-merged");
  const Run m = uavrelay::test::run_tool("uavrelay-experiment-merge" + dirs + " --no-plots --out " + merged.string());
  INFO(m.out);
  REQUIRE(m.code == 0);
  REQUIRE(slurp(merged / "table.md") == slurp(whole / "table.md"));
  REQUIRE(slurp(merged / "provenance.csv") == slurp(whole / "provenance.csv"));
  REQUIRE(slurp(merged / "outages.csv") == slurp(whole / "outages.csv"));
  REQUIRE(read_csv(whole / "outages.csv").size() > 1);  // runs with outages from more than one shard
  REQUIRE_THAT(slurp(whole / "provenance.csv"), Contains("\nruns,8\nshard,0/1\n"));
  std::size_t traces = 0;
  for (const auto& e : fs::directory_iterator(whole / "traces")) {
    REQUIRE(slurp(e.path()) == slurp(merged / "traces" / e.path().filename()));
    ++traces;
  }
  REQUIRE(traces == 8);
  // The summary in the same order with the same numbers (plan_ms_* is wall time).
  const auto a = read_csv(whole / "summary.csv"), b = read_csv(merged / "summary.csv");
  REQUIRE(a.size() == 8);
  REQUIRE(b.size() == 8);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const char* col : {"scenario", "range_m", "algorithm", "horizon", "steps", "star_connected_steps",
                            "graph_connected_steps", "incomplete_steps", "status"}) {
      REQUIRE(a[i].at(col) == b[i].at(col));
    }
  }
  // A shard of another seed, a missing shard, an output that is no shard: status 2, why.
  const auto other = out_dir("shard-other-seed");
  fs::create_directories(other);
  const fs::path seed2 = other / "seed2.yaml";  // the same grid, flown with another noise seed
  std::ofstream(seed2) << "experiment:\n  scenario_file: " << UAVRELAY_SOURCE_DIR
                       << "/configs/scenarios/published.yaml\n  seed: 2\n";
  const std::string other_args = seed2.string() + args.substr(config().size());
  REQUIRE(run(other_args + " --shard 1/3 --out " + (other / "out").string()).code == 0);
  const Run foreign = uavrelay::test::run_tool("uavrelay-experiment-merge " + shards[0].string() + " " + (other / "out").string() +
                                               " " + shards[2].string() + " --no-plots --out " + out_dir("shard-bad").string());
  REQUIRE(foreign.code == 2);
  REQUIRE_THAT(foreign.out, Contains("are not shards of one grid ("));
  REQUIRE_THAT(foreign.out, Contains("seed: 1 vs 2"));
  const Run missing = uavrelay::test::run_tool("uavrelay-experiment-merge " + shards[0].string() + " " + shards[2].string() +
                                               " --no-plots --out " + out_dir("shard-bad2").string());
  REQUIRE(missing.code == 2);
  REQUIRE_THAT(missing.out, Contains("shard 1/3 is missing"));
  REQUIRE(run(args + " --shard 3/3 --out " + out_dir("shard-bad3").string()).code == 2);
}

TEST_CASE("experiment: a radio other than ideal is in the trace names and the provenance", "[tools][experiment]") {
  const auto dir = out_dir("radio-names");
  const Run r = run(config() + " --scenarios 3 --ranges-km 50 --algorithms hybrid --horizons 1 --steps 50 --radio disk"
                    " --no-plots --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(dir / "traces" / "3_50_hybrid_F1_disk.csv"));
  REQUIRE_FALSE(fs::exists(dir / "traces" / "3_50_hybrid_F1.csv"));
  REQUIRE_THAT(slurp(dir / "provenance.csv"), Contains("\nradio,disk\n"));
}

TEST_CASE("experiment: paper preset and a flight log run", "[tools][experiment]") {
  const auto dir = out_dir("paper");
  const Run r = run(config() + " --preset paper --scenarios 1 --ranges-km 100 --algorithms center-of-mass,hybrid"
                    " --horizons 4 --steps 200 --no-plots --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  REQUIRE_THAT(slurp(dir / "table.md"), Contains("information model: paper"));
  REQUIRE(read_csv(dir / "summary.csv").size() == 2);
  const auto log = out_dir("log");
  const Run l = run(config() + " --trajectory " + std::string(UAVRELAY_SOURCE_DIR) +
                    "/configs/flight-logs/example.csv --ranges-km 1 --algorithms midpoint --horizons 1 --no-plots --out " +
                    log.string());
  INFO(l.out);
  REQUIRE(l.code == 0);
  const auto rows = read_csv(log / "summary.csv");
  REQUIRE(rows.size() == 1);
  REQUIRE(rows[0].at("scenario") == "example");
  REQUIRE(rows[0].at("steps") == "121");
}

TEST_CASE("experiment: usage and config errors exit 2 with the place", "[tools][experiment]") {
  REQUIRE(run("--help").code == 0);
  REQUIRE(run(config() + " --algorithms warp-drive").code == 2);
  REQUIRE(run(config() + " --scenarios 99 --out " + out_dir("bad").string()).code == 2);
  const std::string bad = uavrelay::test::temp_file(
      "uavrelay-exp-cfg", "bad.yaml", "experiment:\n  algorithms: [hybrid, warp-drive]\nscenario:\n  source: published\n");
  const Run r = run(bad);
  REQUIRE(r.code == 2);
  REQUIRE_THAT(r.out, Contains("bad.yaml:2:24: experiment.algorithms[1]: unknown algorithm 'warp-drive'"));
}

TEST_CASE("experiment: Ctrl-C keeps the rows already written", "[tools][experiment]") {
  const auto dir = out_dir("interrupt");
  const std::string exe = std::string(UAVRELAY_BINARY_DIR) + "/bin/uavrelay-experiment";
  const std::string cfg = config(), out = dir.string();
  // A grid far longer than the wait below (480 runs at F = 1); each run is short, so
  // the first rows come quickly even under sanitizers.
  std::vector<std::string> args{exe, cfg, "--horizons", "1", "--algorithms",
                                "center-of-mass,single-hop,nearest-point,midpoint,hybrid,bridge",
                                "--jobs", "1", "--no-plots", "--out", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  // Wait until two rows are in (header + 2 lines), then interrupt.
  std::size_t lines = 0;
  for (int i = 0; i < 6000 && lines < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream f(dir / "summary.csv");
    lines = 0;
    for (std::string l; std::getline(f, l);) ++lines;
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(lines >= 3);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 130);
  const auto rows = read_csv(dir / "summary.csv");  // every line complete
  REQUIRE(rows.size() >= 2);
  REQUIRE(rows.size() < 480);
  for (const auto& row : rows) {
    REQUIRE(row.at("steps") == "5120");
    REQUIRE(fs::exists(dir / "traces" / (row.at("scenario") + "_" + row.at("range_m").substr(0, row.at("range_m").size() - 3) +
                                         "_" + row.at("algorithm") + "_F1.csv")));
  }
  for (const auto& e : fs::directory_iterator(dir / "traces")) REQUIRE(e.path().extension() == ".csv");
  // The finished runs' outages are written too, and only theirs.
  std::set<std::string> finished;
  for (const auto& row : rows) finished.insert(row.at("scenario") + "," + row.at("algorithm"));
  for (const auto& o : read_csv(dir / "outages.csv")) REQUIRE(finished.count(o.at("scenario") + "," + o.at("algorithm")) == 1);
}

TEST_CASE("experiment: the build tree's binary finds its default configuration from any working directory",
          "[tools][experiment]") {
  const auto dir = out_dir("elsewhere");
  const auto r = uavrelay::test::run_shell("cd / && " + std::string(UAVRELAY_BINARY_DIR) +
                                           "/bin/uavrelay-experiment --scenarios 1 --ranges-km 50 --algorithms hybrid"
                                           " --horizons 1 --steps 20 --no-plots --out " + dir.string() + " 2>&1");
  INFO(r.out);
  REQUIRE(r.code == 0);
  REQUIRE(read_csv(dir / "summary.csv").size() == 1);
}

TEST_CASE("experiment: every figure is drawn, from the disk radio's trace names too", "[tools][experiment][figures]") {
  const auto dir = out_dir("figures");
  const Run r = run(config() + " --scenarios 3 --ranges-km 15 --algorithms center-of-mass,bridge,regain --horizons 1"
                    " --steps 300 --radio disk --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, !Contains("warning") && !Contains("no trace"));  // the script found every trace it drew
  for (const char* f : {"fig4_trajectories.png", "fig5_connectivity.png", "fig6_relative.png", "fig7_relative_box.png",
                        "fig8_outage_timeline.png", "fig9_reconnect.png"}) {
    INFO(f);
    REQUIRE(fs::exists(dir / f));
    REQUIRE(fs::file_size(dir / f) > 10000);  // a drawn figure, not an empty canvas's few kB
  }
  REQUIRE(read_csv(dir / "outages.csv").size() > 0);  // fig9 had outages to draw
}

// The authors' own scenario 15 trajectory (tests/data/authors-scenario15.csv, from
// their MATLAB code; ../shared/reference) at R = 100 km (docs/results.md, "The `paper`
// preset against the authors' code"). Two references:
//  - their code itself, run in GNU Octave on the averaged estimates this preset plans on
//    (scripts/authors-octave; its output committed as tests/data/authors-code-scenario15.csv):
//    every planner at F = 1 and 4;
//  - the counts of ../shared/reference (their code on their own Monte Carlo draw, which
//    is not public), for the rows that draw does not move: over 20 draws of the averaged
//    estimates single-hop at F = 4 spans 1605-1859 steps and hybrid at F = 4 2084-2124,
//    so those two are compared with their code on our draw only (docs/results.md).
TEST_CASE("experiment: the paper preset on the authors' scenario 15 gives the connected steps of their code run in Octave on the same estimates for every planner and the reference counts where the draw does not move them",
          "[tools][experiment][paper-reference]") {
  const auto dir = out_dir("authors15");
  const Run r = run(config() + " --trajectory " + std::string(UAVRELAY_SOURCE_DIR) +
                    "/tests/data/authors-scenario15.csv --preset paper --ranges-km 100 --horizons 1,4 --no-plots --out " +
                    dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto rows = read_csv(dir / "summary.csv");
  const auto ours = [&](const std::string& algorithm, int horizon) {
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& row) {
      return row.at("algorithm") == algorithm && std::stoi(row.at("horizon")) == horizon;
    });
    REQUIRE(it != rows.end());
    // Their code counts single-hop's star-connected steps, the others' graph-connected ones.
    return std::stod(it->at(algorithm == "single-hop" ? "star_connected_steps" : "graph_connected_steps"));
  };
  const auto code = read_csv(fs::path(UAVRELAY_SOURCE_DIR) / "tests/data/authors-code-scenario15.csv");
  REQUIRE(code.size() == 8);  // 4 planners x F = 1, 4
  for (const auto& c : code) {
    const double theirs = std::stod(c.at("authors_code_steps"));
    INFO("their code in Octave: " << c.at("algorithm") << " F=" << c.at("horizon") << ": " << theirs);
    CHECK(ours(c.at("algorithm"), std::stoi(c.at("horizon"))) == theirs);  // equal (the bar: 1.5 %)
  }
  struct Want {
    const char* algorithm;
    int horizon;
    double authors;
    double within;  ///< relative
  };
  // Within 0.2 % at F = 1 (every draw is) and 1.5 % at F = 4 (the bar).
  const Want reference[] = {
      {"center-of-mass", 1, 1527, 0.0}, {"single-hop", 1, 1909, 0.002},    {"nearest-point", 1, 1890, 0.002},
      {"midpoint", 1, 2049, 0.002},     {"hybrid", 1, 2032, 0.002},        {"nearest-point", 4, 2047, 0.015},
      {"midpoint", 4, 2046, 0.015},
  };
  for (const Want& w : reference) {
    INFO("reference: " << w.algorithm << " F=" << w.horizon << ": " << w.authors);
    CHECK(std::abs(ours(w.algorithm, w.horizon) - w.authors) <= w.within * w.authors);
  }
}

TEST_CASE("experiment: --relays K writes every relay's columns under a _K<k> name and refuses what it cannot fly",
          "[tools][experiment][fleet]") {
  const std::string relays_config = std::string(UAVRELAY_SOURCE_DIR) + "/configs/experiments/relays.yaml";
  const auto dir = out_dir("relays");
  const Run r = run(relays_config + " --scenarios 2 --ranges-km 50 --horizons 1 --steps 80 --relays 3 --no-plots --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, Contains("3 relay(s) (sequential)"));
  REQUIRE_THAT(slurp(dir / "provenance.csv"), Contains("\nrelays,3 sequential\n"));
  const auto rows = read_csv(dir / "traces" / "2_50_bridge_F1_K3.csv");
  REQUIRE(rows.size() == 80);
  for (const auto& row : rows) {
    REQUIRE(row.at("relay_alive") == "1");
    REQUIRE(row.at("relay3_alive") == "1");
    REQUIRE(row.count("relay2_x_m") == 1);
  }
  const auto joint = out_dir("relays-joint");
  REQUIRE(run(relays_config + " --scenarios 2 --ranges-km 50 --horizons 1 --steps 20 --relays 2 --coordination joint --no-plots --out " +
              joint.string()).code == 0);
  REQUIRE(fs::exists(joint / "traces" / "2_50_bridge_F1_K2-joint.csv"));
  const Run bad = run(relays_config + " --steps 5 --relays 3 --coordination joint --no-plots --out " + out_dir("relays-bad").string());
  REQUIRE(bad.code == 2);
  REQUIRE_THAT(bad.out, Contains("joint plans exactly two relays"));
  // K relays under a simulated radio: named after both, and the relays did not hear everything.
  const auto fading = out_dir("relays-fading");
  REQUIRE(run(relays_config + " --scenarios 2 --ranges-km 50 --horizons 1 --steps 1000 --relays 2 --radio fading --no-plots --out " +
              fading.string()).code == 0);
  const auto fading_rows = read_csv(fading / "traces" / "2_50_bridge_F1_fading_K2.csv");
  REQUIRE(fading_rows.size() == 1000);
  long unheard = 0;
  for (const auto& row : fading_rows) {
    for (const auto& [column, value] : row) unheard += column.ends_with("_heard") && value == "0" ? 1 : 0;
  }
  REQUIRE(unheard > 0);
}

TEST_CASE("experiment: the figures find the _K<k> traces and the relays figure draws K against range", "[tools][experiment][figures][fleet]") {
  const std::string relays_config = std::string(UAVRELAY_SOURCE_DIR) + "/configs/experiments/relays.yaml";
  std::string args;
  for (int k : {1, 2}) {
    const auto dir = out_dir("relays-fig" + std::to_string(k));
    const Run r = run(relays_config + " --scenarios 1 --ranges-km 50,100 --horizons 1 --steps 120 --relays " + std::to_string(k) +
                      " --out " + dir.string());
    INFO(r.out);
    REQUIRE(r.code == 0);
    REQUIRE_THAT(r.out, !Contains("warning") && !Contains("no trace"));
    REQUIRE(fs::file_size(dir / "fig4_trajectories.png") > 10000);
    std::ostringstream item;  // (not string +: GCC 12's -Wrestrict false positive)
    item << ' ' << k << '=' << dir.string();
    args += item.str();
  }
  const auto fig = out_dir("relays-figure");
  fs::create_directories(fig);
  const Run p = uavrelay::test::run_shell("/usr/bin/python3 " + std::string(UAVRELAY_SOURCE_DIR) + "/scripts/plot/relays_figure.py --png " +
                                          (fig / "relays.png").string() + " --csv " + (fig / "relays.csv").string() + args + " 2>&1");
  INFO(p.out);
  REQUIRE(p.code == 0);
  REQUIRE(fs::file_size(fig / "relays.png") > 10000);
  const auto rows = read_csv(fig / "relays.csv");
  REQUIRE(rows.size() == 4);  // K = 1, 2 x two ranges, one horizon
  for (const auto& row : rows) REQUIRE(std::stod(row.at("connected_min")) <= std::stod(row.at("feasible_min")) + 1e-9);
}
