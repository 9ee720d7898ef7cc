// The command-line tools as a person runs them: output format, exit codes, errors.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_tool.hpp"
#include "temp_file.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/relay_bounds.hpp"
#include "uavrelay/sim/run.hpp"

using Catch::Contains;

namespace {
using Run = uavrelay::test::ToolRun;
Run run(const std::string& args) { return uavrelay::test::run_tool("" + args); }
// A directory name under the temp directory (not created: the tool would create it).
std::string temp_dir(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("uavrelay-cli-test-" + name)).string();
}
std::string temp_file(const std::string& name, const std::string& text) {
  return uavrelay::test::temp_file("uavrelay-cli-test", name, text);
}
}  // namespace

TEST_CASE("uavrelay-bounds csv equals a direct recomputation", "[tools][bounds]") {
  const Run r = run("uavrelay-bounds --format csv --scenarios 3,7 --ranges-km 50,100");
  REQUIRE(r.code == 0);
  std::istringstream in(r.out);
  std::string header;
  std::getline(in, header);
  REQUIRE(header == "scenario,range_m,steps,single_hop_feasible_steps,multi_hop_feasible_steps");
  for (int s : {3, 7}) {
    const auto traj = uavrelay::mobility::generate_trajectory(uavrelay::mobility::published_scenario(s));
    for (double km : {50.0, 100.0}) {
      const auto b = uavrelay::network::lifetime_bound(traj.positions(), km * 1000);
      std::string line;
      std::getline(in, line);
      REQUIRE(line == std::to_string(s) + "," + std::to_string(static_cast<int>(km * 1000)) + "," +
                          std::to_string(b.steps) + "," + std::to_string(b.single_hop_feasible_steps) +
                          "," + std::to_string(b.multi_hop_feasible_steps));
    }
  }
}

TEST_CASE("uavrelay-bounds --relays adds the K-relay bound per row, as the library computes it", "[tools][bounds][relays]") {
  const Run r = run("uavrelay-bounds --format csv --scenarios 4 --ranges-km 50 --relays 2,3");
  REQUIRE(r.code == 0);
  std::istringstream in(r.out);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  REQUIRE(header == "range_m,steps,single_hop_feasible_steps,multi_hop_feasible_steps,relays2_feasible_steps,relays3_feasible_steps");
  const auto pos = uavrelay::mobility::generate_trajectory(uavrelay::mobility::published_scenario(4)).positions();
  const auto b = uavrelay::network::lifetime_bound(pos, 50000.0);
  const long two = uavrelay::network::relays_feasible_steps(pos, 50000.0, 2);
  const long three = uavrelay::network::relays_feasible_steps(pos, 50000.0, 3);
  REQUIRE(line == "50000," + std::to_string(b.steps) + "," + std::to_string(b.single_hop_feasible_steps) + "," +
                      std::to_string(b.multi_hop_feasible_steps) + "," + std::to_string(two) + "," + std::to_string(three));
  REQUIRE(b.multi_hop_feasible_steps <= two);  // a second relay never hurts
  REQUIRE(two <= three);
  REQUIRE(run("uavrelay-bounds --relays 1").code == 2);  // K = 1 is the multi-hop column already
}

TEST_CASE("uavrelay-handover: the survivor against its reference, both relays and one relay, as the library flies them", "[tools][handover][fleet]") {
  const std::string args = "uavrelay-handover --format csv --ranges-km 30 --deaths 150,300 --steps 600";
  const std::string scenario_file = std::string(UAVRELAY_SOURCE_DIR) + "/configs/scenarios/eight-trackers.yaml";
  for (const std::string radio : {"ideal", "fading"}) {
    const Run r = run(args + " --radio " + radio + " " + scenario_file);
    INFO(radio << "\n" << r.out);
    REQUIRE(r.code == 0);
    std::istringstream in(r.out);
    std::string line;
    std::getline(in, line);
    REQUIRE(line == "scenario,range_m,death_step,steps_after,survivor_connected_steps,reference_connected_steps,"
                    "both_connected_steps,lone_connected_steps");
    // Scenario 3, death at 150: recomputed here.
    auto cfg = uavrelay::config::load_scenario(scenario_file);
    cfg.steps = 600;
    cfg.relays = 2;
    cfg.radio.kind = *uavrelay::radio::parse_radio_kind(radio);
    const auto trajs = uavrelay::config::build_trajectories(cfg);
    auto s = uavrelay::config::run_settings(cfg, uavrelay::sim::Algorithm::kBridge, 2, 30000.0, trajs[2].step_s, 1, 2);
    s.fleet.dies_at_step[1] = 150;
    const auto count = [](const uavrelay::sim::RunResult& run, std::size_t from) {
      long n = 0;
      for (std::size_t k = from; k < run.rows.size(); ++k) n += run.rows[k].score.graph_connected ? 1 : 0;
      return n;
    };
    const long survivor = count(uavrelay::sim::run_online(trajs[2], s), 150);
    const long reference = count(uavrelay::sim::run_alone_from(trajs[2], s, 1, 150), 0);
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) rows.push_back(uavrelay::test::split_csv(line));
    REQUIRE(rows.size() == 10);  // 5 scenarios x 2 deaths
    const auto& row = rows[4];
    REQUIRE(row[0] == "3");
    REQUIRE(row[2] == "150");
    REQUIRE(row[3] == "450");
    REQUIRE(std::stol(row[4]) == survivor);
    REQUIRE(std::stol(row[5]) == reference);
    // The ideal radio: the survivor is its reference on every row (it re-plans for the
    // new fleet at once). Fading draws relay 2's links under another node number alone.
    if (radio == "ideal") {
      for (const auto& x : rows) REQUIRE(x[4] == x[5]);
    } else {
      REQUIRE(survivor != reference);
    }
  }
  // The table's last line sums every row of the CSV.
  const Run csv = run(args + " " + scenario_file), table = run("uavrelay-handover --ranges-km 30 --deaths 150,300 --steps 600 " + scenario_file);
  REQUIRE(table.code == 0);
  long sums[5] = {0, 0, 0, 0, 0};
  std::istringstream rows_in(csv.out);
  std::string row_line;
  std::getline(rows_in, row_line);
  while (std::getline(rows_in, row_line)) {
    const auto f = uavrelay::test::split_csv(row_line);
    for (int c = 0; c < 5; ++c) sums[c] += std::stol(f[static_cast<std::size_t>(3 + c)]);
  }
  const std::string last = table.out.substr(table.out.rfind("all"));
  std::istringstream last_in(last);
  std::string word, ratio;
  long after = 0, survivor = 0, reference = 0, both = 0, lone = 0;
  last_in >> word >> after >> survivor >> reference >> ratio >> both >> lone;
  INFO(table.out);
  REQUIRE(word == "all");
  REQUIRE(std::vector<long>{after, survivor, reference, both, lone} == std::vector<long>{sums[0], sums[1], sums[2], sums[3], sums[4]});
  REQUIRE(run("uavrelay-handover --deaths 6000").code == 2);  // after the end of the scenarios
}

TEST_CASE("uavrelay-bounds reads a flight log: one step per row per tracker", "[tools][bounds]") {
  const Run r = run("uavrelay-bounds --format csv --ranges-km 1 --trajectory " +
                    std::string(UAVRELAY_SOURCE_DIR) + "/configs/flight-logs/example.csv");
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, Contains("range_m,steps,single_hop_feasible_steps,multi_hop_feasible_steps\n1000,121,"));
}

TEST_CASE("tools exit 2 on usage and config errors, 0 on --help", "[tools]") {
  REQUIRE(run("uavrelay-bounds --help").code == 0);
  REQUIRE(run("uavrelay-estimator --help").code == 0);
  REQUIRE(run("uavrelay-handover --help").code == 0);
  REQUIRE(run("uavrelay-bounds --ranges-km -5").code == 2);
  REQUIRE(run("uavrelay-bounds --no-such-flag").code == 2);
  const Run bad = run("uavrelay-bounds " + temp_file("bad.yaml", "network:\n  ranges_km: [10, -1]\n"));
  REQUIRE(bad.code == 2);
  REQUIRE_THAT(bad.out, Contains("bad.yaml:2:19: network.ranges_km[1]: must be > 0"));
  const Run log = run("uavrelay-bounds --trajectory " + temp_file("bad.csv", "t_s,id,x_m,y_m\n0,1,0,0\n2,1,x,0\n"));
  REQUIRE(log.code == 2);
  REQUIRE_THAT(log.out, Contains("bad.csv:3:3"));
}

TEST_CASE("uavrelay-experiment refuses empty and repeated list items, values past the limits and an empty --out, before any run",
          "[tools][errors]") {
  const std::string exp = "uavrelay-experiment " + std::string(UAVRELAY_SOURCE_DIR) + "/configs/experiments/paper.yaml --no-plots ";
  const auto refused = [&](const std::string& args, const std::string& why) {
    const Run r = run(exp + args);
    INFO(args << "\n" << r.out);
    REQUIRE(r.code == 2);
    REQUIRE_THAT(r.out, Contains(why));
    REQUIRE_THAT(r.out, !Contains("progress:"));  // refused before any run started
  };
  refused("--scenarios 1,,2 --out " + temp_dir("x1"), "--scenarios: '1,,2' has an empty item");
  refused("--scenarios 1,2,1 --out " + temp_dir("x2"), "--scenarios: '1' is given twice");
  refused("--algorithms hybrid,hybrid --out " + temp_dir("x3"), "--algorithms: 'hybrid' is given twice");
  refused("--horizons 4,4 --out " + temp_dir("x4"), "--horizons: '4' is given twice");
  refused("--ranges-km 100,100 --out " + temp_dir("x5"), "--ranges-km: '100' is given twice");
  refused("--horizons 50 --out " + temp_dir("x6"), "--horizons");
  refused("--jobs 100000 --out " + temp_dir("x7"), "--jobs");
  refused("--ranges-km 1e306 --out " + temp_dir("x8"), "--ranges-km");
  refused("--out ''", "--out: must name a directory");
  refused("--out /proc/uavrelay-nowhere", "--out: cannot create /proc/uavrelay-nowhere");
  // A flight log at 2000 m/s (every estimate NaN and status 0 before).
  const std::string fast = temp_file("fast.csv", "t_s,id,x_m,y_m\n0,1,0,0\n2,1,4000,0\n0,2,0,0\n2,2,0,10\n");
  refused("--trajectory " + fast + " --ranges-km 1 --out " + temp_dir("x9"), "fast.csv:3:3: id 1 moves at 2000 m/s since line 2");
}

TEST_CASE("uavrelay-estimator writes the RMSE CSV", "[tools][estimator]") {
  const auto dir = std::filesystem::temp_directory_path() / "uavrelay-est-test";
  const Run r = run("uavrelay-estimator --runs 3 --steps 40 --no-plot --out " + dir.string());
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, Contains("steady-state RMSE"));
  std::ifstream f(dir / "estimator_rmse.csv");
  std::string header;
  std::getline(f, header);
  REQUIRE(header == "step,t_s,rmse_position_m,rmse_velocity_mps,mean_nees");
  int rows = 0;
  for (std::string line; std::getline(f, line);) ++rows;
  REQUIRE(rows == 40);
}
