#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "temp_file.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/mobility/flight_log.hpp"

using namespace uavrelay::config;
using Catch::Contains;

namespace {
// The ConfigError message a parser gives for `yaml`, or "no error".
template <class Parse>
std::string error_of(Parse parse, const std::string& yaml, const std::string& file) {
  try {
    (void)parse(yaml, file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
std::string where(const std::string& yaml) { return error_of(parse_scenario, yaml, "s.yaml"); }
std::string where_experiment(const std::string& yaml) { return error_of(parse_experiment, yaml, "x.yaml"); }
std::string where_mission_file(const std::string& yaml) { return error_of(parse_mission, yaml, "m.yaml"); }
}  // namespace

TEST_CASE("an empty scenario file gives the published defaults", "[config]") {
  const ScenarioConfig c = parse_scenario("", "empty.yaml");
  REQUIRE(c.source == TrajectorySource::kPublished);
  REQUIRE(c.published.size() == 20);
  REQUIRE(c.ranges_m == std::vector<double>{50000, 100000, 150000, 200000});
  REQUIRE(c.controls.controls().size() == 9);
  REQUIRE(c.steps == 5120);
  REQUIRE(c.step_s == 2.0);
}

TEST_CASE("values and units are read", "[config]") {
  const ScenarioConfig c = parse_scenario(R"(
scenario:
  source: fleet
  steps: 100
  trackers:
    - {id: 7, start_m: [1, 2], heading_deg: 90, speed_mps: 20, turn_set_deg: [0, 30]}
network:
  ranges_km: [1.5]
relay:
  turns_deg: [-10, 10]
estimation:
  process_noise: paper-eq6
  filter_noise: {position_sigma_m: 30}
)", "s.yaml");
  REQUIRE(c.source == TrajectorySource::kFleet);
  REQUIRE(c.trackers.at(0).id == 7);
  REQUIRE(c.trackers[0].heading_rad == Approx(M_PI / 2));
  REQUIRE(c.trackers[0].turn_set_rad[1] == Approx(M_PI / 6));
  REQUIRE(c.ranges_m == std::vector<double>{1500.0});
  REQUIRE(c.controls.turns_rad.size() == 2);
  REQUIRE(c.filter.process_noise == uavrelay::estimation::ProcessNoise::kPaperEq6Diagonal);
  REQUIRE(c.filter.noise.position_sigma_m == 30.0);
  REQUIRE(c.filter.noise.velocity_sigma_mps == 0.3);  // default kept
  const auto t = build_trajectories(c);
  REQUIRE(t.size() == 1);
  REQUIRE(t[0].steps() == 100);
  REQUIRE(t[0].ids == std::vector<uavrelay::mobility::UavId>{7});
}

TEST_CASE("errors name file, line, column and key", "[config][errors]") {
  // Unknown key.
  REQUIRE_THAT(where("scenario:\n  stpes: 3\n"), Contains("s.yaml:2:3: scenario.stpes: unknown key"));
  REQUIRE_THAT(where("netwrk: {}\n"), Contains("s.yaml:1:1: netwrk: unknown key"));
  // Wrong type.
  REQUIRE_THAT(where("scenario:\n  steps: many\n"), Contains("s.yaml:2:10: scenario.steps: expected an integer"));
  REQUIRE_THAT(where("network:\n  ranges_km: 5\n"), Contains("s.yaml:2:14: network.ranges_km: expected a list"));
  // Out of range.
  REQUIRE_THAT(where("network:\n  ranges_km: [50, -1]\n"), Contains("s.yaml:2:19: network.ranges_km[1]: must be > 0"));
  REQUIRE_THAT(where("relay:\n  speeds_mps: []\n"), Contains("s.yaml:2:15: relay.speeds_mps: must not be empty"));
  REQUIRE_THAT(where("relay:\n  turns_deg: []\n"), Contains("relay.turns_deg: must not be empty"));
  REQUIRE_THAT(where("scenario:\n  step_s: 0\n"), Contains("s.yaml:2:11: scenario.step_s: must be within [0.01, 3600] s"));
  REQUIRE_THAT(where("scenario:\n  step_s: -2\n"), Contains("scenario.step_s: must be within [0.01, 3600] s"));
  REQUIRE_THAT(where("scenario:\n  source: fleet\n"), Contains("s.yaml:2:3: scenario: source 'fleet' needs at least one tracker"));
  REQUIRE_THAT(where("scenario:\n  source: fleet\n  trackers: []\n"), Contains("scenario.trackers: source 'fleet' needs"));
  REQUIRE_THAT(where("scenario:\n  published: [0]\n"), Contains("s.yaml:2:15: scenario.published[0]: published scenario ids are 1..20"));
  REQUIRE_THAT(where("scenario:\n  source: fleet\n  trackers:\n    - {id: 1, heading_deg: 0, speed_mps: 3}\n"),
               Contains("s.yaml:4:7: scenario.trackers[0].start_m: required key is missing"));
  REQUIRE_THAT(where("scenario: [1, 2\n"), Contains("s.yaml:") && Contains("YAML syntax error"));
  REQUIRE_THAT(where("estimation:\n  process_noise: exact\n"), Contains("estimation.process_noise: must be"));
}

TEST_CASE("experiment files validate algorithms, horizons and presets", "[config][errors]") {
  const ExperimentConfig x = parse_experiment("experiment:\n  algorithms: [hybrid]\n  horizons: [1, 8]\n", "x.yaml");
  REQUIRE(x.algorithms == std::vector<uavrelay::sim::Algorithm>{uavrelay::sim::Algorithm::kHybrid});
  REQUIRE(x.horizons == std::vector<int>{1, 8});
  REQUIRE(x.scenario.published.size() == 20);
  REQUIRE_THAT(where_experiment("experiment:\n  horizons: [0]\n"), Contains("x.yaml:2:14: experiment.horizons[0]: must be within 1..8"));
  REQUIRE_THAT(where_experiment("experiment:\n  algorithms: [greedy]\n"), Contains("experiment.algorithms[0]: unknown algorithm 'greedy'"));
  REQUIRE_THAT(where_experiment("experiment:\n  preset: fast\n"), Contains("experiment.preset: must be online or paper"));
  REQUIRE_THAT(where_experiment("experiment:\n  jobs: 1\nextra: 2\n"), Contains("x.yaml:3:1: extra: unknown key"));
}

TEST_CASE("bad inputs are refused at load: repeated keys and list items, values past the limits, a directory for a file",
          "[config][errors]") {
  // A repeated key would keep its first value silently (yaml-cpp answers with the first).
  REQUIRE_THAT(where_experiment("experiment:\n  jobs: 1\n  jobs: 2\n"),
               Contains("x.yaml:3:3: experiment.jobs: duplicate key (first at line 2)"));
  REQUIRE_THAT(where("scenario:\n  steps: 3\nscenario:\n  steps: 4\n"), Contains("s.yaml:3:1: scenario: duplicate key"));
  // Past config::limits (the CLI checks the same constants).
  REQUIRE_THAT(where_experiment("experiment:\n  horizons: [50]\n"), Contains("x.yaml:2:14: experiment.horizons[0]: must be within 1..8"));
  REQUIRE_THAT(where_experiment("experiment:\n  jobs: 100000\n"), Contains("x.yaml:2:9: experiment.jobs: must be within 1..256"));
  REQUIRE_THAT(where("network:\n  ranges_km: [1e306]\n"), Contains("s.yaml:2:15: network.ranges_km[0]: must be <= 10000 km"));
  REQUIRE_THAT(where("relay:\n  speeds_mps: [10, 1e300]\n"), Contains("s.yaml:2:20: relay.speeds_mps[1]: must be <= 1000 m/s"));
  REQUIRE_THAT(where("scenario:\n  source: random\n  random:\n    scenarios: 1000000000\n"),
               Contains("s.yaml:4:16: scenario.random.scenarios: must be within 1..100000"));
  REQUIRE_THAT(where("scenario:\n  source: random\n  random:\n    trackers: 1000\n"),
               Contains("scenario.random.trackers: must be within 1..64"));
  REQUIRE_THAT(where("scenario:\n  source: random\n  random:\n    speeds_mps: [1e300]\n"),
               Contains("scenario.random.speeds_mps[0]: must be <= 1000 m/s"));
  REQUIRE_THAT(where("scenario:\n  steps: 1000000000000\n"), Contains("scenario.steps: must be within 1..10000000"));
  REQUIRE_THAT(where_mission_file("mission:\n  qos_file: /nonexistent/qos.xml\n"),
               Contains("m.yaml:2:13: mission.qos_file: no such file: /nonexistent/qos.xml"));
  REQUIRE_THAT(where_mission_file("mission:\n  range_km: 1e306\n"), Contains("m.yaml:2:13: mission.range_km: must be <= 10000 km"));
  // Repeats in set-like lists, named at the repeat.
  REQUIRE_THAT(where_experiment("experiment:\n  algorithms: [hybrid, bridge, hybrid]\n"),
               Contains("x.yaml:2:32: experiment.algorithms[2]: repeats element [0]"));
  REQUIRE_THAT(where_experiment("experiment:\n  horizons: [1, 4, 4]\n"), Contains("experiment.horizons[2]: repeats element [1]"));
  REQUIRE_THAT(where("network:\n  ranges_km: [50, 100, 50]\n"), Contains("network.ranges_km[2]: repeats element [0]"));
  // A directory where a file belongs (it read as an empty file: the defaults ran).
  const auto dir = std::filesystem::temp_directory_path() / ("uavrelay-config-dir-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  REQUIRE_THROWS_WITH(load_scenario(dir.string()), Contains("is a directory, not a file"));
  REQUIRE_THROWS_WITH(parse_experiment("experiment:\n  scenario_file: " + dir.string() + "\n", "x.yaml"),
                      Contains("x.yaml:2:18: experiment.scenario_file: is a directory, not a scenario file"));
  REQUIRE_THROWS_WITH(parse_mission("mission:\n  scenario_file: /nonexistent/s.yaml\n", "m.yaml"),
                      Contains("m.yaml:2:18: mission.scenario_file: no such file: /nonexistent/s.yaml"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("shipped configs load and build trajectories", "[config]") {
  const std::string root = UAVRELAY_SOURCE_DIR;
  const ScenarioConfig pub = load_scenario(root + "/configs/scenarios/published.yaml");
  REQUIRE(pub.published.size() == 20);
  const ScenarioConfig eight = load_scenario(root + "/configs/scenarios/eight-trackers.yaml");
  REQUIRE(eight.random.trackers == 8);
  ScenarioConfig small = eight;
  small.steps = 10;
  const auto t = build_trajectories(small);
  REQUIRE(t.size() == 5);
  REQUIRE(t[0].trackers() == 8);
  const ScenarioConfig fleet = load_scenario(root + "/configs/scenarios/fleet-example.yaml");
  REQUIRE(build_trajectories(fleet).at(0).trackers() == 4);
  const ScenarioConfig log = load_scenario(root + "/configs/scenarios/flight-log-example.yaml");
  const auto lt = build_trajectories(log);
  REQUIRE(lt.at(0).steps() == 121);
  REQUIRE(lt[0].name == "example");
  const ExperimentConfig paper = load_experiment(root + "/configs/experiments/paper.yaml");
  REQUIRE(paper.algorithms.size() == 5);
  REQUIRE(paper.horizons == std::vector<int>{1, 4});
  REQUIRE(paper.scenario.published.size() == 20);
  REQUIRE_THROWS_WITH(load_scenario(root + "/configs/none.yaml"), Contains("none.yaml:0:0: cannot open file"));
}

TEST_CASE("mission discovery: multicast by default, a discovery server or unicast peers, located errors",
          "[config][mission][discovery]") {
  const auto where_mission = [](const std::string& yaml) { return error_of(parse_mission, yaml, "m.yaml"); };
  REQUIRE(parse_mission("mission: {}\n", "d.yaml").discovery.mode == DiscoveryMode::kMulticast);
  const auto server = parse_mission(
      "mission:\n  discovery: server\n  discovery_servers: [\"10.0.0.1:11812\", \"192.168.1.255\"]\n", "s.yaml");
  REQUIRE(server.discovery.mode == DiscoveryMode::kServer);
  REQUIRE(server.discovery.servers ==
          std::vector<Endpoint>{{"10.0.0.1", 11812}, {"192.168.1.255", kDefaultDiscoveryServerPort}});
  const auto peers = parse_mission("mission:\n  discovery: peers\n  peers: [10.0.0.2, \"10.0.0.3:7412\"]\n", "p.yaml");
  REQUIRE(peers.discovery.mode == DiscoveryMode::kPeers);
  REQUIRE(peers.discovery.peers == std::vector<Endpoint>{{"10.0.0.2", 0}, {"10.0.0.3", 7412}});
  REQUIRE(to_string(DiscoveryMode::kPeers) == "peers");
  REQUIRE_THAT(where_mission("mission:\n  discovery: zeroconf\n"),
               Contains("m.yaml:2:14: mission.discovery: must be multicast, server or peers; got 'zeroconf'"));
  REQUIRE_THAT(where_mission("mission:\n  discovery: server\n"), Contains("server discovery needs mission.discovery_servers"));
  REQUIRE_THAT(where_mission("mission:\n  discovery: peers\n"), Contains("peers discovery needs mission.peers"));
  REQUIRE_THAT(where_mission("mission:\n  peers: [10.0.0.2]\n"), Contains("mission.peers: only used with discovery: peers"));
  REQUIRE_THAT(where_mission("mission:\n  discovery: server\n  discovery_servers: []\n"),
               Contains("must list at least one ADDR[:PORT]"));
  REQUIRE_THAT(where_mission("mission:\n  discovery: server\n  discovery_servers: [\"uav_1:11811\"]\n"),
               Contains("m.yaml:3:23: mission.discovery_servers[0]: expected an IPv4 address or host name with an optional "
                        ":PORT, got 'uav_1:11811'"));
  REQUIRE(parse_mission("mission:\n  discovery: server\n  discovery_servers: [discovery, \"gs-1.local:7400\"]\n", "h.yaml")
              .discovery.servers == std::vector<Endpoint>{{"discovery", kDefaultDiscoveryServerPort}, {"gs-1.local", 7400}});
  Endpoint e;
  for (const char* bad : {"10.0.0", "10.0.0.256", "10.0.0.1.", "1..2.3", "10.0.0.1:", "10.0.0.1:0", "10.0.0.1:65536",
                          "10.0.0.1:80x", "", ":11811", "-uav", "uav-", "a..b", "uav 1", "uav_1"}) {
    INFO(bad);
    REQUIRE(parse_endpoint(bad, e).has_value());
  }
  REQUIRE_FALSE(parse_endpoint("0.0.0.0:65535", e).has_value());
  REQUIRE(e == Endpoint{"0.0.0.0", 65535});
}

TEST_CASE("mission files: values, defaults and located errors", "[config][mission]") {
  const auto where_mission = [](const std::string& yaml) { return error_of(parse_mission, yaml, "m.yaml"); };
  const MissionConfig m = parse_mission(R"(
mission:
  scenario: "7"
  range_km: 50
  algorithm: bridge
  horizon: 2
  time: realtime
  time_scale: 4
  domain_id: 9
  steps: 100
scenario:
  source: published
)", "m.yaml");
  REQUIRE(m.scenario_id == "7");
  REQUIRE(m.range_m == 50000.0);
  REQUIRE(m.algorithm == uavrelay::sim::Algorithm::kBridge);
  REQUIRE(m.horizon == 2);
  REQUIRE(m.time == TimeMode::kRealTime);
  REQUIRE(m.time_scale == 4.0);
  REQUIRE(m.domain_id == 9);
  REQUIRE(m.scenario.steps == 100);
  const MissionConfig d = parse_mission("mission: {}\n", "d.yaml");
  REQUIRE(d.scenario_id == "1");
  REQUIRE_FALSE(d.start_on_command);
  REQUIRE(parse_mission("mission:\n  start: command\n", "c.yaml").start_on_command);
  REQUIRE_THAT(where_mission("mission:\n  start: later\n"), Contains("m.yaml:2:10: mission.start: must be auto or command; got 'later'"));
  REQUIRE(d.time == TimeMode::kLockstep);
  REQUIRE(d.algorithm == uavrelay::sim::Algorithm::kHybrid);
  REQUIRE_THAT(where_mission("mission:\n  scenario: \"21\"\n"),
               Contains("m.yaml:2:13: mission.scenario: no scenario '21' in the scenario set (have: 1, 2,"));
  REQUIRE_THAT(where_mission("scenario:\n  source: published\n"),
               Contains("m.yaml:1:1: mission: required section is missing: this is not a mission file"));
  REQUIRE_THAT(where_mission("mission:\n  horizon: 9\n"), Contains("m.yaml:2:12: mission.horizon: must be within 1..8"));
  REQUIRE_THAT(where_mission("mission:\n  domain_id: 231\n"), Contains("m.yaml:2:14: mission.domain_id: must be within 0..230"));
  REQUIRE_THAT(where_mission("mission:\n  time: fast\n"), Contains("mission.time: must be lockstep or realtime"));
  REQUIRE_THAT(where_mission("mission:\n  algorithm: warp\n"), Contains("mission.algorithm: unknown algorithm 'warp'"));
  REQUIRE_THAT(where_mission("mission:\n  colour: red\n"), Contains("m.yaml:2:3: mission.colour: unknown key"));
  // The geodetic origin of the mission frame (autopilot adapters).
  REQUIRE_FALSE(d.origin);
  const auto o = parse_mission("mission:\n  origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488}\n", "o.yaml").origin;
  REQUIRE(o);
  REQUIRE(o->lat_deg == 47.3977);
  REQUIRE(o->lon_deg == 8.5456);
  REQUIRE(o->alt_m == 488.0);
  REQUIRE_THAT(where_mission("mission:\n  origin: {lat_deg: 47.4, lon_deg: 8.5}\n"),
               Contains("m.yaml:2:11: mission.origin.alt_m: required key is missing"));
  REQUIRE_THAT(where_mission("mission:\n  origin: {lat_deg: 89.5, lon_deg: 8.5, alt_m: 0}\n"),
               Contains("m.yaml:2:21: mission.origin.lat_deg: must be within [-85, 85] degrees"));
  REQUIRE_THAT(where_mission("mission:\n  origin: {lat_deg: 1, lon_deg: 2, alt_m: 3, datum: wgs84}\n"),
               Contains("mission.origin.datum: unknown key"));
  const std::string root = UAVRELAY_SOURCE_DIR;
  for (const char* f : {"paper", "eight-trackers", "sixteen-trackers", "radio", "eight-trackers-two-relays", "low-bandwidth"}) {
    const auto mm = load_mission(root + "/configs/missions/" + f + ".yaml");
    const auto names = scenario_names(mm.scenario);
    REQUIRE(std::find(names.begin(), names.end(), mm.scenario_id) != names.end());
    REQUIRE(build_trajectories(mm.scenario).size() == names.size());
  }
  REQUIRE(load_mission(root + "/configs/missions/eight-trackers-two-relays.yaml").scenario.relays == 2);
  // mission.link: the low-bandwidth mission says so; lan is the default; anything else is refused at the key.
  REQUIRE(load_mission(root + "/configs/missions/low-bandwidth.yaml").low_bandwidth);
  REQUIRE_FALSE(load_mission(root + "/configs/missions/sixteen-trackers.yaml").low_bandwidth);
  REQUIRE_FALSE(parse_mission("mission:\n  steps: 5\n  link: lan\n", "m.yaml").low_bandwidth);
  REQUIRE_THAT(where_mission("mission:\n  link: radio\n"), Contains("m.yaml:2:9: mission.link: must be lan or low_bandwidth; got 'radio'"));
}

TEST_CASE("a flight log bounds steps: fewer truncate, more are an error at the steps key, before any run",
          "[config][errors]") {
  // 0..10 s every 2 s: 6 steps.
  const std::string log = uavrelay::test::temp_file("uavrelay-config-steps", "six.csv",
                                                    "t_s,id,x_m,y_m\n0,1,0,0\n10,1,100,0\n0,2,0,0\n10,2,0,100\n");
  const std::string dir = std::filesystem::path(log).parent_path().string();
  const std::string scenario = "scenario:\n  source: flight_log\n  flight_log: " + log + "\n";
  // Without steps: the whole log.
  REQUIRE(build_trajectories(parse_scenario(scenario, dir + "/s.yaml")).front().steps() == 6);
  // Fewer: the first steps, the same states as the whole log's.
  const auto whole = build_trajectories(parse_scenario(scenario, dir + "/s.yaml")).front();
  const auto four = build_trajectories(parse_scenario(scenario + "  steps: 4\n", dir + "/s.yaml")).front();
  REQUIRE(four.steps() == 4);
  for (std::size_t k = 0; k < 4; ++k) REQUIRE(four.states[k][1].position_m == whole.states[k][1].position_m);
  // More: refused where steps is written, naming the log and its length.
  REQUIRE_THAT(error_of(parse_scenario, scenario + "  steps: 7\n", dir + "/s.yaml"),
               Contains("s.yaml:4:10: scenario.steps: is 7 but the flight log " + log + " has only 6 steps"));
  // The same for a mission's steps over an inline flight-log scenario.
  REQUIRE_THAT(error_of(parse_mission, "mission:\n  steps: 100\n" + scenario, dir + "/m.yaml"),
               Contains("m.yaml:2:10: mission.steps: is 100 but the flight log"));
  REQUIRE(parse_mission("mission:\n  steps: 6\n" + scenario, dir + "/m.yaml").scenario.steps == 6);
}

TEST_CASE("a flight log is read once: the loader's copy builds the run, the file may go after loading",
          "[config]") {
  const std::string log = uavrelay::test::temp_file("uavrelay-config-once", "once.csv",
                                                    "t_s,id,x_m,y_m\n0,1,0,0\n10,1,100,0\n0,2,0,0\n10,2,0,100\n");
  const std::string dir = std::filesystem::path(log).parent_path().string();
  // steps (checked against the log) and an algorithm (checked against its trackers):
  // both checks and the run share one read of the file.
  auto m = parse_mission("mission:\n  steps: 5\n  algorithm: hybrid\nscenario:\n  source: flight_log\n  flight_log: " +
                             log + "\n",
                         dir + "/m.yaml");
  const auto whole = uavrelay::mobility::load_flight_log(log, m.scenario.step_s);
  std::filesystem::remove(log);
  const auto built = build_trajectories(m.scenario);
  REQUIRE(built.size() == 1);
  REQUIRE(built.front().steps() == 5);
  for (std::size_t k = 0; k < 5; ++k) REQUIRE(built.front().states[k][1].position_m == whole.states[k][1].position_m);
  // Another step size is another grid: read again (the file is gone: its error).
  m.scenario.step_s = 1.0;
  REQUIRE_THROWS_AS(build_trajectories(m.scenario), uavrelay::mobility::FlightLogError);
}

TEST_CASE("a file name too long for the system is a located error, not an exception of another kind",
          "[config][errors]") {
  // Found by tests/fuzz/fuzz_config: std::filesystem threw filesystem_error (name too
  // long), which no caller expects from a loader.
  const std::string name(5000, 'a');
  REQUIRE_THAT(error_of(parse_experiment, "experiment:\n  scenario_file: " + name + "\n", "x.yaml"),
               Contains("x.yaml:2:18: experiment.scenario_file: cannot read"));
  // A flight log by that name: the loader's own error, when the run's trajectory loads.
  const auto m = parse_mission("mission:\n  steps: 5\nscenario:\n  source: flight_log\n  flight_log: " + name + "\n", "m.yaml");
  REQUIRE_THROWS_AS(build_trajectories(m.scenario), uavrelay::mobility::FlightLogError);
}

TEST_CASE("multi-hop algorithms are refused at load for more trackers than eq. 28's exact probability supports",
          "[config][errors]") {
  using uavrelay::sim::Algorithm;
  for (const Algorithm a : {Algorithm::kNearestPoint, Algorithm::kMidpoint, Algorithm::kHybrid, Algorithm::kBridge}) {
    REQUIRE_FALSE(algorithm_fits(a, 19).has_value());
    REQUIRE(algorithm_fits(a, 20).has_value());
  }
  REQUIRE_FALSE(algorithm_fits(Algorithm::kSingleHop, 64).has_value());
  REQUIRE_FALSE(algorithm_fits(Algorithm::kCenterOfMass, 64).has_value());
  const std::string twenty = "scenario:\n  source: random\n  random:\n    trackers: 20\n";
  // The default algorithms include multi-hop ones: refused at the section.
  REQUIRE_THAT(where_experiment("experiment:\n  horizons: [1]\n" + twenty),
               Contains("x.yaml:2:3: experiment: nearest-point supports at most 19 trackers") &&
                   Contains("this scenario has 20: use single-hop or center-of-mass"));
  // Named ones: at the one that does not fit.
  REQUIRE_THAT(where_experiment("experiment:\n  algorithms: [single-hop, bridge]\n" + twenty),
               Contains("x.yaml:2:28: experiment.algorithms[1]: bridge supports at most 19 trackers"));
  REQUIRE(parse_experiment("experiment:\n  algorithms: [single-hop, center-of-mass]\n" + twenty, "x.yaml").algorithms.size() == 2);
  REQUIRE(parse_experiment("experiment:\n  algorithms: [bridge]\n" + std::string("scenario:\n  source: random\n  random:\n    trackers: 19\n"), "x.yaml")
              .algorithms.size() == 1);
  // A mission: at mission.algorithm, or at the section for the default (hybrid).
  REQUIRE_THAT(where_mission_file("mission:\n  algorithm: midpoint\n" + twenty),
               Contains("m.yaml:2:14: mission.algorithm: midpoint supports at most 19 trackers"));
  REQUIRE_THAT(where_mission_file("mission:\n  horizon: 1\n" + twenty), Contains("m.yaml:2:3: mission: hybrid supports at most 19"));
  REQUIRE(parse_mission("mission:\n  algorithm: single-hop\n" + twenty, "m.yaml").algorithm == Algorithm::kSingleHop);
}

TEST_CASE("network.radio: the model and its parameters, each run's R and seed, refused by missions at its key",
          "[config][radio]") {
  using uavrelay::radio::RadioKind;
  const std::string yaml =
      "network:\n  ranges_km: [50, 100]\n  radio:\n    model: disk\n    link_loss: 0.2\n    per_hop_delay_steps: 2\n";
  const auto c = parse_scenario(yaml, "s.yaml");
  REQUIRE(c.radio.kind == RadioKind::kDisk);
  REQUIRE(c.radio.link_loss == 0.2);
  REQUIRE(c.radio.per_hop_delay_steps == 2);
  // R is the run's range; the seed its own stream of the run's, the same for every algorithm.
  const auto a = run_settings(c, uavrelay::sim::Algorithm::kHybrid, 2, 50000.0, 2.0, 7, 0);
  const auto b = run_settings(c, uavrelay::sim::Algorithm::kBridge, 4, 100000.0, 2.0, 7, 0);
  REQUIRE(a.radio.range_m == 50000.0);
  REQUIRE(b.radio.range_m == 100000.0);
  REQUIRE(a.radio.seed == b.radio.seed);
  REQUIRE(a.radio.seed != a.seed);
  REQUIRE(run_settings(c, uavrelay::sim::Algorithm::kHybrid, 2, 50000.0, 2.0, 7, 1).radio.seed != a.radio.seed);
  const auto f = parse_scenario("network:\n  radio:\n    model: fading\n    path_loss_exponent: 3\n    shadowing_sigma_db: 6\n",
                                "s.yaml");
  REQUIRE(f.radio.kind == RadioKind::kFading);
  REQUIRE(f.radio.path_loss_exponent == 3.0);
  REQUIRE(f.radio.shadowing_sigma_db == 6.0);
  REQUIRE(parse_scenario("scenario:\n  steps: 10\n", "s.yaml").radio.kind == RadioKind::kIdeal);  // the default
  // Bad values: located.
  REQUIRE_THAT(error_of(parse_scenario, "network:\n  radio:\n    model: mesh\n", "s.yaml"),
               Contains("s.yaml:3:12: network.radio.model: must be one of ideal, disk, fading; got 'mesh'"));
  REQUIRE_THAT(error_of(parse_scenario, "network:\n  radio:\n    link_loss: 1\n", "s.yaml"),
               Contains("s.yaml:3:16: network.radio.link_loss: must be in [0, 1)"));
  REQUIRE_THAT(error_of(parse_scenario, "network:\n  radio:\n    per_hop_delay_steps: -1\n", "s.yaml"),
               Contains("network.radio.per_hop_delay_steps: must be within 0..1000"));
  REQUIRE_THAT(error_of(parse_scenario, "network:\n  radio:\n    range_km: 5\n", "s.yaml"),
               Contains("network.radio.range_km"));  // unknown key: R is network.ranges_km
  // A mission flies a simulated radio (uavrelay-radio) in lockstep and in real time
  // (issue #35, item 4).
  REQUIRE(parse_mission("mission:\n  steps: 5\nnetwork:\n  radio:\n    model: disk\n", "m.yaml").scenario.radio.kind ==
          RadioKind::kDisk);
  const auto realtime = parse_mission("mission:\n  steps: 5\n  time: realtime\nnetwork:\n  radio:\n    model: fading\n", "m.yaml");
  REQUIRE(realtime.time == TimeMode::kRealTime);
  REQUIRE(realtime.scenario.radio.kind == RadioKind::kFading);
}

TEST_CASE("relay.count and relay.coordination: several relays, refused where they do not fly", "[config][errors][fleet]") {
  const ScenarioConfig c = parse_scenario("relay:\n  count: 3\n", "s.yaml");
  REQUIRE(c.relays == 3);
  REQUIRE(c.coordination == uavrelay::sim::Coordination::kSequential);
  const auto rs = run_settings(c, uavrelay::sim::Algorithm::kBridge, 1, 1000.0, 2.0, 1, 0);
  REQUIRE(rs.fleet.relays == 3);
  REQUIRE(parse_scenario("relay:\n  count: 2\n  coordination: joint\n", "s.yaml").coordination ==
          uavrelay::sim::Coordination::kJoint);
  REQUIRE_THAT(where("relay:\n  count: 0\n"), Contains("s.yaml:2:10: relay.count: must be within 1..4"));
  REQUIRE_THAT(where("relay:\n  count: 3\n  coordination: joint\n"), Contains("s.yaml:3:17: relay.coordination: joint plans exactly two relays"));
  REQUIRE_THAT(where("relay:\n  coordination: vote\n"), Contains("relay.coordination: must be sequential or joint"));
  // K relays fly a simulated radio too (each hears what the radio network brings it).
  REQUIRE(parse_scenario("network:\n  radio: {model: disk}\nrelay:\n  count: 2\n", "s.yaml").relays == 2);
  REQUIRE_THAT(where_experiment("experiment:\n  preset: paper\nrelay:\n  count: 2\n"),
               Contains("experiment.preset: the paper preset flies one relay"));
  // Each relay plans on the trackers and the others: 18 trackers and 2 relays are 19 other nodes (allowed), 3 relays 20.
  REQUIRE_FALSE(algorithm_fits(uavrelay::sim::Algorithm::kBridge, 18, 2).has_value());
  REQUIRE(algorithm_fits(uavrelay::sim::Algorithm::kBridge, 18, 3).has_value());
  // Missions fly K relays as K processes; the joint reference (in process only) is
  // refused at its key, before any work.
  const auto two = parse_mission("mission:\n  algorithm: bridge\nrelay:\n  count: 2\n", "m.yaml");
  REQUIRE(two.scenario.relays == 2);
  // mission.relays: the mission's K, over the scenario's relay.count.
  REQUIRE(parse_mission("mission:\n  algorithm: bridge\n  relays: 3\n", "m.yaml").scenario.relays == 3);
  REQUIRE(parse_mission("mission:\n  algorithm: bridge\n  relays: 1\nrelay:\n  count: 2\n", "m.yaml").scenario.relays == 1);
  REQUIRE_THAT(where_mission_file("mission:\n  relays: 5\n"), Contains("m.yaml:2:11: mission.relays: must be within 1..4"));
  REQUIRE(parse_mission("mission:\n  relays: 2\nnetwork:\n  radio: {model: disk}\n", "m.yaml").scenario.relays == 2);
  REQUIRE_THAT(where_mission_file("mission:\n  algorithm: bridge\nrelay:\n  count: 2\n  coordination: joint\n"),
               Contains("m.yaml:5:17: relay.coordination: joint is the centralised reference, in process only"));
}

TEST_CASE("a flight log faster than the relay's filter bank accepts is refused by default, and the key raises both limits",
          "[config][errors]") {
  // 200 m/s east, every 2 s: faster than the bank's 150 m/s plausibility limit.
  const std::string log = uavrelay::test::temp_file("uavrelay-config-speed", "fast.csv",
                                                    "t_s,id,x_m,y_m\n0,1,0,0\n2,1,400,0\n4,1,800,0\n0,2,0,0\n4,2,0,100\n");
  const std::string dir = std::filesystem::path(log).parent_path().string();
  const std::string scenario = "scenario:\n  source: flight_log\n  flight_log: " + log + "\n";
  const ScenarioConfig plain = parse_scenario(scenario, dir + "/s.yaml");
  const double bank_limit = uavrelay::estimation::FilterBankSettings{}.max_speed_mps;
  REQUIRE(plain.max_tracker_speed_mps == bank_limit);
  REQUIRE_THROWS_WITH(build_trajectories(plain), Contains("fast.csv:3:3: id 1 moves at 200 m/s since line 2, more than 150 m/s "
                                                          "(scenario.max_tracker_speed_mps, default"));
  REQUIRE(relay_settings(plain, uavrelay::sim::Algorithm::kBridge, 2, 1000.0, 2.0).filter.max_speed_mps == bank_limit);
  // Raised to 250: the log flies, and the relay's bank accepts what it flies.
  const ScenarioConfig fast = parse_scenario(scenario + "  max_tracker_speed_mps: 250\n", dir + "/s.yaml");
  REQUIRE(build_trajectories(fast).front().steps() == 3);
  const auto settings = relay_settings(fast, uavrelay::sim::Algorithm::kBridge, 2, 1000.0, 2.0);
  REQUIRE(settings.filter.max_speed_mps == 250.0);
  REQUIRE(settings.filter.max_accel_mps2 == uavrelay::estimation::FilterBankSettings{}.max_accel_mps2);  // unchanged
  uavrelay::estimation::TelemetrySample s;
  s.id = 1;
  s.velocity_mps = {200.0, 0.0, 0.0};
  uavrelay::estimation::FilterBank strict{uavrelay::estimation::FilterBankSettings{}};
  uavrelay::estimation::FilterBank raised{settings.filter};
  REQUIRE(strict.ingest(s) == uavrelay::estimation::SampleVerdict::kRejectedImplausible);
  REQUIRE(raised.ingest(s) == uavrelay::estimation::SampleVerdict::kInitialized);
  // Beyond config::limits: refused at the key.
  REQUIRE_THAT(where(scenario + "  max_tracker_speed_mps: 1001\n"), Contains("s.yaml:4:26: scenario.max_tracker_speed_mps: must be <= 1000 m/s"));
}

TEST_CASE("generated trackers are held to the filter bank's speed limit too: refused above it, flown when the key raises it",
          "[config][errors]") {
  // A fleet tracker at 200 m/s: the bank (150 m/s) would refuse every sample it sends.
  const std::string fleet = "scenario:\n  source: fleet\n  trackers:\n    - {id: 1, start_m: [0, 0], heading_deg: 0, speed_mps: 200}\n";
  REQUIRE_THAT(where(fleet), Contains("s.yaml:4:59: scenario.trackers[0].speed_mps: 200 m/s (plus 5 sigma of velocity noise"));
  // The margin is the sensor's velocity noise: 148 m/s with sigma 0.3 (5 sigma 1.5) passes
  // 150, 149 does not; with sigma 0 both fly.
  const std::string near = "scenario:\n  source: fleet\n  trackers:\n    - {id: 1, start_m: [0, 0], heading_deg: 0, speed_mps: ";
  const std::string noise = "estimation:\n  sensor_noise: {position_sigma_m: 3, velocity_sigma_mps: 0.3, accel_sigma_mps2: 0.3}\n";
  REQUIRE_NOTHROW(parse_scenario(near + "148}\n" + noise, "s.yaml"));
  REQUIRE_THAT(where(near + "149}\n" + noise), Contains("scenario.trackers[0].speed_mps: 149 m/s (plus 5 sigma of velocity noise, 1.5 m/s)"));
  REQUIRE_NOTHROW(parse_scenario(near + "149}\nestimation:\n  sensor_noise: {velocity_sigma_mps: 0}\n", "s.yaml"));
  // Random trackers likewise, named at the speed that is too fast.
  REQUIRE_THAT(where("scenario:\n  source: random\n  random:\n    speeds_mps: [20, 400]\n"),
               Contains("s.yaml:4:22: scenario.random.speeds_mps[1]: 400 m/s"));
  // Raised: the fleet flies and the relay's bank accepts what it flies.
  const ScenarioConfig raised = parse_scenario(fleet + "  max_tracker_speed_mps: 250\n", "s.yaml");
  REQUIRE(relay_settings(raised, uavrelay::sim::Algorithm::kBridge, 2, 1000.0, 2.0).filter.max_speed_mps == 250.0);
  // The default keeps the bank's own limit (and every existing trace as it was).
  const ScenarioConfig plain = parse_scenario("scenario:\n  source: random\n", "s.yaml");
  REQUIRE(relay_settings(plain, uavrelay::sim::Algorithm::kBridge, 2, 1000.0, 2.0).filter.max_speed_mps ==
          uavrelay::estimation::FilterBankSettings{}.max_speed_mps);
}
