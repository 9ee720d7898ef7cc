// What uavrelay-launch starts (mission::launch_plan) and what it says at the end
// (mission::launch_report), without processes.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "uavrelay/mission/launch_plan.hpp"

using namespace uavrelay;
using namespace uavrelay::mission;

namespace {

LaunchSettings fleet() {
  LaunchSettings s;
  s.bin_dir = "/opt/bin";
  s.mission_file = "m.yaml";
  s.out_dir = "out";
  s.domain = 42;
  s.relays = 2;
  s.radio = false;
  s.tracker_ids = {3, 5};
  return s;
}

std::vector<std::string> names(const std::vector<LaunchChild>& c) {
  std::vector<std::string> n;
  for (const auto& x : c) n.push_back(x.name);
  return n;
}

}  // namespace

TEST_CASE("launch plan: recorder, every relay, the radio, the trackers and the clock last, each with the mission's arguments", "[mission][launch]") {
  LaunchSettings s = fleet();
  const auto plan = launch_plan(s);
  CHECK(names(plan) == std::vector<std::string>{"recorder", "relay1", "relay2", "tracker3", "tracker5", "clock"});
  CHECK(plan[0].argv == std::vector<std::string>{"/opt/bin/uavrelay-recorder", "--out", "out", "--config", "m.yaml", "--domain", "42"});
  CHECK(plan[2].argv == std::vector<std::string>{"/opt/bin/uavrelay-relay", "--out", "out", "--relay-index", "2", "--config", "m.yaml", "--domain", "42"});
  CHECK(plan[4].argv == std::vector<std::string>{"/opt/bin/uavrelay-tracker", "--id", "5", "--config", "m.yaml", "--domain", "42"});
  CHECK(plan[5].argv == std::vector<std::string>{"/opt/bin/uavrelay-clock", "--config", "m.yaml", "--domain", "42"});
  // UAV processes are restartable; the recorder and the clock are infrastructure.
  std::vector<bool> uav;
  for (const auto& c : plan) uav.push_back(c.uav);
  CHECK(uav == std::vector<bool>{false, true, true, true, true, false});
  CHECK(std::none_of(plan.begin(), plan.end(), [](const auto& c) { return c.server; }));
}

TEST_CASE("launch plan: one relay keeps the name relay, and a radio, real time, observers, discovery, MCAP and an own discovery server", "[mission][launch]") {
  LaunchSettings s = fleet();
  s.relays = 1;
  s.radio = true;
  s.time_scale = 2.5;
  s.observers = 1;
  s.discovery_servers = {"127.0.0.1:11811"};
  s.own_discovery_server = std::pair{std::string("127.0.0.1"), 11811};
  s.record_mcap = true;
  s.mcap_compression = "lz4";
  const auto plan = launch_plan(s);
  CHECK(names(plan) == std::vector<std::string>{"discovery", "recorder", "relay", "radio", "tracker3", "tracker5", "clock"});
  CHECK(plan[0].argv == std::vector<std::string>{"fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", "11811"});
  CHECK(plan[0].server);
  CHECK(plan[1].argv == std::vector<std::string>{"/opt/bin/uavrelay-recorder", "--out", "out", "--mcap", "mission.mcap", "--mcap-compression", "lz4", "--config", "m.yaml",
                                                 "--domain", "42", "--time-scale", "2.5", "--observers", "1", "--discovery-server", "127.0.0.1:11811"});
  CHECK(plan[2].argv == std::vector<std::string>{"/opt/bin/uavrelay-relay", "--out", "out", "--config", "m.yaml", "--domain", "42",
                                                 "--time-scale", "2.5", "--observers", "1", "--discovery-server", "127.0.0.1:11811"});
  CHECK_FALSE(plan[3].uav);  // the radio is infrastructure
  s.discovery_servers.clear();
  s.own_discovery_server.reset();
  s.peers = {"10.0.0.2", "10.0.0.3:7412"};
  const auto peers = launch_plan(s);
  CHECK(peers[0].argv == std::vector<std::string>{"/opt/bin/uavrelay-recorder", "--out", "out", "--mcap", "mission.mcap", "--mcap-compression", "lz4", "--config", "m.yaml",
                                                  "--domain", "42", "--time-scale", "2.5", "--observers", "1", "--peer", "10.0.0.2", "--peer", "10.0.0.3:7412"});
}

TEST_CASE("launch plan: --child-args appends words to the named child only, and a malformed spec or an unknown name is refused", "[mission][launch]") {
  auto plan = launch_plan(fleet());
  const auto before = plan;
  CHECK_FALSE(inject_args(plan, {"clock=--max-steps-per-s 100", "tracker5=--crash-after-step 7"}));
  CHECK(plan[5].argv.size() == before[5].argv.size() + 2);
  CHECK(plan[5].argv.back() == "100");
  CHECK(plan[4].argv.back() == "7");
  CHECK(plan[0].argv == before[0].argv);
  CHECK(inject_args(plan, {"clock"}) == std::optional<std::string>("clock: expected NAME=ARGS"));
  CHECK(inject_args(plan, {"tracker9=--x"}) == std::optional<std::string>("tracker9=--x: the mission has no process tracker9"));
}

TEST_CASE("launch report: rejected samples are the rejected rows' counts", "[mission][launch]") {
  CHECK(rejected_samples("uav_id,verdict,count\n1,accepted,300\n1,rejected,4\n2,rejected,3\n") == 7);
  CHECK(rejected_samples("uav_id,verdict,count\n") == 0);
}

namespace {

sim::SummaryRow summary(long steps, long incomplete, sim::RunStatus status) {
  sim::SummaryRow r{"1", 100000.0, "hybrid", 4, {}, status};
  r.totals.steps = steps;
  r.totals.incomplete_steps = incomplete;
  r.totals.graph_connected_steps = steps / 2;
  r.totals.graph_feasible_steps = steps;
  r.totals.star_connected_steps = steps / 4;
  r.totals.star_feasible_steps = steps / 2;
  return r;
}

}  // namespace

TEST_CASE("launch report: a STOP keeps status 0 and the last line says where the mission stopped, never complete", "[mission][launch]") {
  LaunchOutcome o;
  o.summary = summary(120, 0, sim::RunStatus::kPartial);
  o.step_s = 2.0;
  o.verdicts = {{"out/relay_samples.csv", 0}};
  o.status = 0;
  const auto lines = launch_report(o);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0].text ==
        "\nconnectivity summary: scenario 1, hybrid F=4, R = 100 km, 120 steps (4.0 min), recording partial\n"
        "  network connected (multi-hop): 2.0 min = 50.0 % of the run, 50.0 % of the 4.0 min it could be\n"
        "  star (single-hop):             1.0 min = 25.0 % of the run, bound 2.0 min\n");
  CHECK(lines[1].text == "  telemetry samples rejected by the relay: 0 (details: out/relay_samples.csv)\n");
  CHECK(lines[2].text == "mission status 0: stopped at step 119 (partial) (120 steps recorded, 0 incomplete)\n");
  CHECK_FALSE(lines[2].problem);
}

TEST_CASE("launch report: incomplete steps, a missing verdict file, the dead, and status 3 as a problem line", "[mission][launch]") {
  LaunchOutcome o;
  o.summary = summary(100, 6, sim::RunStatus::kIncomplete);
  o.relays = 2;
  o.verdicts = {{"out/relay1_samples.csv", 5}, {"out/relay2_samples.csv", std::nullopt}};
  o.died = {"tracker2", "relay2"};
  o.status = 3;
  o.figure = "out/fig4_trajectories.png";
  o.summary->totals.plans_missed = 9;
  const auto lines = launch_report(o);
  REQUIRE(lines.size() == 7);
  CHECK(lines[1].text == "  incomplete steps: 6 of 100 (marked in the trace: columns complete, missing)\n");
  CHECK(lines[2].text == "  out/relay2_samples.csv is missing: that relay's rejected samples are not counted\n");
  CHECK(lines[2].problem);
  CHECK(lines[3].text == "  telemetry samples rejected by the relays: 5 (details: out/relay1_samples.csv, out/relay2_samples.csv)\n");
  CHECK(lines[4].text == "  UAV processes that died during the mission: tracker2, relay2\n");
  CHECK(lines[4].problem);
  CHECK(lines[5].text == "  trajectories: out/fig4_trajectories.png\n");
  CHECK(lines[6].text == "mission status 3: completed with incomplete steps (100 steps recorded, 6 incomplete, 9 relay steps planned without a peer's plan)\n");
  CHECK(lines[6].problem);
}

TEST_CASE("launch report: no summary written (the recorder never finished) is said in the last line", "[mission][launch]") {
  LaunchOutcome o;
  o.verdicts = {{"out/relay_samples.csv", std::nullopt}};
  o.status = 4;
  const auto lines = launch_report(o);
  REQUIRE(lines.size() == 3);
  CHECK(lines[2].text.rfind("mission status 4: ", 0) == 0);
  CHECK(lines[2].text.find(" (no summary written)\n") != std::string::npos);
  CHECK(lines[2].problem);
}
