#pragma once
// Scenario and experiment files (YAML) turned into plain settings structs. The
// structs carry defaults with units in their names; the loaders validate every
// value and report the first problem as a ConfigError (file:line:column and key).
// Schema and defaults: docs/configuration.md.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uavrelay/autopilot/geodetic.hpp"
#include "uavrelay/config/error.hpp"
#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/estimation/kalman.hpp"
#include "uavrelay/mobility/relay.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/sim/nodes.hpp"
#include "uavrelay/sim/run.hpp"
#include "uavrelay/sim/sensors.hpp"

namespace uavrelay::config {

enum class TrajectorySource { kPublished, kFleet, kRandom, kFlightLog };

struct ScenarioConfig {
  std::string file;  ///< where it was loaded from ("" for defaults)
  TrajectorySource source = TrajectorySource::kPublished;
  std::vector<int> published{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20};
  std::uint64_t seed = mobility::kPublishedSeed;
  double step_s = 2.0;
  int steps = 5120;
  /// `steps` was given. A flight log then flies its first `steps` steps, and a `steps`
  /// beyond the log is a configuration error at that key; otherwise the whole log.
  bool steps_set = false;
  // source: fleet
  std::vector<mobility::TrackerSpec> trackers;
  int turn_interval_steps = 64;
  // source: random (scenarios 1..random_scenarios, each its own seed)
  mobility::RandomFleetOptions random;
  int random_scenarios = 1;
  // source: flight_log (resolved relative to the file)
  std::string flight_log_path;
  /// scenario.max_tracker_speed_mps: the fastest a tracker flies. A flight log faster
  /// than this (logged velocity, or distance over time between samples) is refused, and
  /// so is a generated tracker (scenario.trackers[].speed_mps, random.speeds_mps) whose
  /// speed plus 5 sigma of the sensor's velocity noise passes it. Default: the relay's
  /// filter bank's plausibility limit (estimation::FilterBankSettings::max_speed_mps,
  /// 150 m/s), so a tracker the relay would reject as implausible is refused before any
  /// run; a larger value (up to limits::kMaxSpeedMps) raises the bank's speed limit with it.
  double max_tracker_speed_mps = estimation::FilterBankSettings{}.max_speed_mps;
  /// The flight log as the loader read it, with the path and step it was read with, so
  /// that loading a config and building its trajectories parse the file once. Empty
  /// when it was not read or did not load; build_trajectories() then reads the file
  /// (and reports what is wrong with it, located in the log).
  struct LoadedFlightLog {
    std::string path;
    double step_s = 0.0;
    std::shared_ptr<const mobility::Trajectory> trajectory;
  };
  LoadedFlightLog loaded_flight_log;

  std::vector<double> ranges_m{50000.0, 100000.0, 150000.0, 200000.0};
  /// network.radio: which telemetry reaches the relay (in process; range_m and seed
  /// are each run's: run_settings sets them). Default ideal: the paper's grid.
  radio::RadioSettings radio;
  sim::SensorSettings sensors;        ///< true sensor noise
  estimation::KalmanModel filter;     ///< what the relay's filters assume
  mobility::ControlSet controls;      ///< relay control set (default: the paper's 9)
  double relay_start_heading_rad = 0.7853981633974483;  ///< 45 deg (authors' code)
  double uncertainty_k_s = 10.0;      ///< r_i = k |v_i| (paper-notes §2)
  double bridge_lookahead_s = 600.0;  ///< the bridge planner's anticipation (docs/planner-bridge.md)
  /// relay.count and relay.coordination: K relays (sim/fleet.hpp; issue 14; a mission's
  /// mission.relays overrides the count), under any radio (relays forward over relay-relay
  /// links: radio::Radio::deliver_to_relays). A mission
  /// refuses the joint reference at its key (in process only; joint_mission_error).
  int relays = 1;
  sim::Coordination coordination = sim::Coordination::kSequential;
  std::shared_ptr<const ConfigError> joint_mission_error;
};

/// What is wrong with flying `algorithm` with `trackers` trackers (the multi-hop
/// algorithms support at most limits::kMaxTrackersMultiHop), or nullopt. The loaders
/// check it against what a file names; uavrelay-experiment against its flags.
[[nodiscard]] std::optional<std::string> algorithm_fits(sim::Algorithm algorithm, std::size_t trackers, int relays = 1);

/// The trajectories a scenario config describes, one per scenario, named by id.
[[nodiscard]] std::vector<mobility::Trajectory> build_trajectories(const ScenarioConfig& config);

/// The scenario ids build_trajectories() will produce, in order, without building them.
[[nodiscard]] std::vector<std::string> scenario_names(const ScenarioConfig& config);

/// The relay's settings for one run of a scenario config (the one mapping used by
/// uavrelay-experiment, uavrelay-relay and the tests).
[[nodiscard]] sim::RelaySettings relay_settings(const ScenarioConfig& config, sim::Algorithm algorithm, int horizon,
                                                double range_m, double step_s);

/// Loads a scenario file. Throws ConfigError.
[[nodiscard]] ScenarioConfig load_scenario(const std::string& path);
/// Parses scenario YAML text; `file` names it in errors. Throws ConfigError.
[[nodiscard]] ScenarioConfig parse_scenario(const std::string& yaml, const std::string& file);

/// Algorithm names accepted in experiment files and on command lines.
[[nodiscard]] const std::vector<std::string>& known_algorithms();

/// The information model of an experiment (docs/paper-mapping.md): `online` filters
/// the sensors' samples as the relay would; `paper` uses the authors' averaged estimates.
enum class Preset { kOnline, kPaper };
[[nodiscard]] std::string_view to_string(Preset p);
/// nullopt for an unknown name ("online", "paper").
[[nodiscard]] std::optional<Preset> parse_preset(std::string_view name);

struct ExperimentConfig {
  std::string file;
  ScenarioConfig scenario;
  std::vector<sim::Algorithm> algorithms = sim::paper_algorithms();
  std::vector<int> horizons{1, 4};
  Preset preset = Preset::kOnline;
  int jobs = 1;
  int paper_estimate_runs = 100;  ///< M of the `paper` preset's averaged estimates
  std::uint64_t seed = 1;         ///< sensor noise of scenario k: derive_seed(seed, k)
};

/// Loads an experiment file: an `experiment:` section and either an inline
/// `scenario:` section (same keys as a scenario file) or `experiment.scenario_file`.
[[nodiscard]] ExperimentConfig load_experiment(const std::string& path);
[[nodiscard]] ExperimentConfig parse_experiment(const std::string& yaml, const std::string& file);

enum class TimeMode {
  kLockstep,  ///< the clock waits for every participant: faster than real time, deterministic
  kRealTime,  ///< the clock ticks on the wall clock (scaled by time_scale)
};

/// A mission: one scenario flown by one process per UAV (services/, docs/architecture.md).
/// The host and UDP port of a discovery server or an initial peer.
struct Endpoint {
  std::string address;       ///< dotted IPv4 (10.0.0.1) or a host name, resolved (IPv4) by the process at start
  std::uint16_t port = 0;    ///< 0 (peers only): the well-known discovery ports of that host
  friend bool operator==(const Endpoint&, const Endpoint&) = default;
};
/// Parses "HOST" or "HOST:PORT" (HOST: dotted IPv4 or an RFC 1123 host name). Returns
/// the reason when it is not one.
[[nodiscard]] std::optional<std::string> parse_endpoint(const std::string& text, Endpoint& out);
inline constexpr std::uint16_t kDefaultDiscoveryServerPort = 11811;  ///< Fast DDS's and ROS 2's default

/// How the mission's processes find each other (docs/deploy.md, "Discovery").
enum class DiscoveryMode {
  kMulticast,  ///< RTPS simple discovery over UDP multicast (the default; one LAN)
  kServer,     ///< Fast DDS Discovery Server: clients of `servers` (no multicast)
  kPeers,      ///< simple discovery over unicast to `peers` only (no multicast at all)
};
[[nodiscard]] std::string_view to_string(DiscoveryMode mode);
struct Discovery {
  DiscoveryMode mode = DiscoveryMode::kMulticast;
  std::vector<Endpoint> servers;  ///< kServer: servers[i] is the server with id i
  std::vector<Endpoint> peers;    ///< kPeers
};

/// Command-line discovery over a mission's: servers ("ADDR:PORT", server mode; port
/// 11811 when left out) or peers ("ADDR[:PORT]", peers mode); both empty: unchanged.
/// Returns what is wrong, naming the flag (--discovery-server, --peer).
[[nodiscard]] std::optional<std::string> override_discovery(const std::vector<std::string>& servers,
                                                            const std::vector<std::string>& peers, Discovery& discovery);

struct MissionConfig {
  std::string file;
  ScenarioConfig scenario;
  std::string scenario_id = "1";     ///< which trajectory of the scenario set (its name)
  double range_m = 100000.0;
  sim::Algorithm algorithm = sim::Algorithm::kHybrid;
  int horizon = 4;
  std::uint64_t seed = 1;            ///< as experiment.seed: the same noise as uavrelay-experiment
  TimeMode time = TimeMode::kLockstep;
  double time_scale = 1.0;           ///< real time: simulated seconds per wall second
  int domain_id = 0;                 ///< DDS domain (0..230)
  double lease_s = 2.0;              ///< liveliness lease: a silent UAV is declared lost after it
  /// Lockstep: steps in flight at once (1: the plain barrier; 2: the trackers sense the
  /// next step while the relay plans; the trace is the same).
  int lockstep_window = 3;
  std::string qos_file;              ///< XML QoS profiles (empty: <share>/uavrelay/dds/uavrelay_qos.xml)
  /// mission.link: lan (the profile as it is) or low_bandwidth (discovery, liveliness and
  /// heartbeats slowed for narrow radio links: docs/deploy.md, "A low-bandwidth link").
  bool low_bandwidth = false;
  std::string out_dir = "results/mission";
  /// mission.security: DDS Security with the identities in this directory (relative
  /// paths from the mission file's); empty: off. Layout: security::fleet_files.
  std::string security_dir;
  /// Topic namespace (ROS 2 name token); empty: rt/tracker1/..., set: rt/<ns>/tracker1/...
  std::string mission_namespace;
  /// The launcher restarts a UAV process (tracker, relay) that died, with back-off.
  bool restart = true;
  int restart_limit = 5;             ///< restarts per process before the launcher gives up on it
  /// mission.observers: readers outside the mission (rosbag2, a ROS 2 tool, uavrelay-view)
  /// that must receive every sample of the mission's data topics. Lockstep: the processes
  /// start only once that many reliable readers of each of their topics are discovered,
  /// and report a step done only once every matched reader acknowledged its samples
  /// (docs/ros2.md, "Recording a lockstep mission"). 0: nobody is waited for.
  int observers = 0;
  Discovery discovery;               ///< mission.discovery, .discovery_servers, .peers
  /// mission.start: auto (when everyone is ready) or command (a START on rt/mission/command).
  bool start_on_command = false;
  /// mission.origin {lat_deg, lon_deg, alt_m}: the ENU frame's place on the globe.
  /// Needed by autopilot sources and sinks (they refuse to start without it).
  std::optional<autopilot::Geodetic> origin;
};

/// Loads a mission file: a `mission:` section with either `mission.scenario_file` or
/// inline scenario sections. Throws ConfigError.
[[nodiscard]] MissionConfig load_mission(const std::string& path);
/// What is wrong with a mission's security and discovery together, or nullopt: DDS
/// Security through a Fast DDS Discovery Server does not work with Fast DDS 2.9's
/// fast-discovery-server, which has no identity (secure participants refuse to
/// exchange endpoints through it: "RTPS_EDP Error: Security manager returns an error";
/// the mission never starts). The loader refuses it at the key, the services after
/// --discovery-server.
[[nodiscard]] std::optional<std::string> security_discovery_conflict(const MissionConfig& m);
[[nodiscard]] MissionConfig parse_mission(const std::string& yaml, const std::string& file);

/// The engine's settings for one online run (relay, sensors, noise seed): the one
/// mapping used by uavrelay-experiment, the services and the tests. `ordinal` is the
/// scenario's place in its set (the noise does not depend on which others run).
[[nodiscard]] sim::RunSettings run_settings(const ScenarioConfig& config, sim::Algorithm algorithm, int horizon,
                                            double range_m, double step_s, std::uint64_t seed, std::size_t ordinal);
/// The same for a mission's run (its scenario, algorithm, horizon, range and seed).
[[nodiscard]] sim::RunSettings run_settings(const MissionConfig& mission, double step_s, std::size_t ordinal);

}  // namespace uavrelay::config
