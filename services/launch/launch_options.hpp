#pragma once
// The launcher's options, the mission they make (the config with its overrides, a
// discovery server of the launch's own for a large fleet) and, at the end, what the
// launcher reads back for its report (summary.csv, the relays' sample verdicts, the
// trajectory figure).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "children.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/cli/plot.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/report.hpp"

namespace uavrelay::launch {

struct LaunchOptions {
  std::string mission_file;
  std::string out_dir;
  int domain = -1;
  double time_scale = 0.0;
  int observers = -1;
  bool no_plots = false;
  bool record_mcap = false;
  std::string mcap_compression = "zstd";
  bool restart_on = false, restart_off = false;
  std::vector<std::string> inject;
  std::vector<std::string> discovery_servers, peers;
  bool start_server = false, multicast_discovery = false;
  Scheduling scheduling = Scheduling::kAuto;
};

inline void add_launch_options(CLI::App& app, LaunchOptions& o, const char* argv0) {
  o.mission_file = cli::default_data_file("configs/missions/paper.yaml", argv0);
  app.add_option("mission", o.mission_file, "mission YAML")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--out", o.out_dir, "output directory (default: the mission's out)");
  app.add_option("--domain", o.domain, "DDS domain id (overrides the mission)")->check(CLI::Range(0, config::limits::kMaxDomainId));
  app.add_option("--time-scale", o.time_scale, "run in real time at this speed-up instead of lockstep")
      ->check(cli::in_range(config::limits::kMinTimeScale, config::limits::kMaxTimeScale));
  app.add_flag("--no-plots", o.no_plots, "skip the trajectory PNG");
  app.add_option("--observers", o.observers,
                 "readers outside the mission (rosbag2, uavrelay-view) that must receive every sample: lockstep waits for "
                 "them (overrides mission.observers; docs/ros2.md)")
      ->check(CLI::Range(0, config::limits::kMaxObservers));
  auto* mcap_flag = app.add_flag("--mcap", o.record_mcap, "also record the mission's topics into <out>/mission.mcap (Foxglove, rosbag2: docs/viewing.md)");
  app.add_option("--mcap-compression", o.mcap_compression, "the recordings' chunk compression")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}))
      ->capture_default_str()
      ->needs(mcap_flag);
  auto* on = app.add_flag("--restart", o.restart_on, "restart a UAV process that dies (default: the mission's restart key, on-failure)");
  app.add_flag("--no-restart", o.restart_off, "never restart a UAV process")->excludes(on);
  auto* server_opt = app.add_option("--discovery-server", o.discovery_servers,
                 "ADDR:PORT of a Fast DDS Discovery Server for every process (repeat for ids 0, 1, ...; overrides the mission)");
  app.add_option("--peer", o.peers, "ADDR[:PORT] of an initial peer for every process: unicast discovery (repeat; overrides the mission)")
      ->excludes(server_opt);
  app.add_flag("--start-discovery-server", o.start_server,
               "start fast-discovery-server (id 0) on the first discovery server's address and port, stop it at the end");
  app.add_flag("--multicast-discovery", o.multicast_discovery,
               fmt::format("keep the mission's multicast discovery above {} trackers (default there: a discovery server of "
                           "the launch's own on 127.0.0.1, started and stopped with the mission)",
                           kServerAboveTrackers));
  app.add_option("--scheduling", o.scheduling,
                 "auto (batch in lockstep, normal in real time), batch (SCHED_BATCH: fewer context switches) "
                 "or normal (the policy the launcher runs under)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, Scheduling>{
          {"auto", Scheduling::kAuto}, {"batch", Scheduling::kBatch}, {"normal", Scheduling::kNormal}}))
      ->default_str("auto");
  app.add_option("--child-args", o.inject, "testing: NAME=ARGS appended to one child's first command line")->group("");
}

/// The mission as launched: its config with the options applied, and what to start.
struct Launch {
  config::MissionConfig config;
  mission::LaunchSettings settings;
  bool restarts = true;
};

/// Loads the mission and applies the options (usage errors, status 2, before anything starts).
inline Launch prepare(LaunchOptions o, const char* argv0) {
  Launch l;
  config::MissionConfig& m = l.config;
  m = config::load_mission(o.mission_file);
  if (o.time_scale > 0.0) m.time = config::TimeMode::kRealTime;
  if (auto why = config::override_discovery(o.discovery_servers, o.peers, m.discovery)) throw cli::UsageError(*why);
  if (auto why = config::security_discovery_conflict(m)) throw cli::UsageError("--discovery-server: " + *why);
  if (o.start_server && m.discovery.mode != config::DiscoveryMode::kServer) {
    throw cli::UsageError("--start-discovery-server needs server discovery (mission.discovery: server or --discovery-server)");
  }
  // Tracker ids come from the scenario (build it once, here).
  const auto trajs = config::build_trajectories(m.scenario);
  const auto traj = std::find_if(trajs.begin(), trajs.end(), [&](const auto& t) { return t.name == m.scenario_id; });
  // A large fleet on one host: every participant discovering every other by multicast
  // is quadratic and saturates two cores (at 64 trackers: ready after 38-60 s and
  // 26 steps/s; with a server 5 s and 96; docs/performance.md, "Swarm scale").
  if (!o.multicast_discovery && m.discovery.mode == config::DiscoveryMode::kMulticast && m.security_dir.empty() &&
      traj->ids.size() > kServerAboveTrackers) {
    if (on_path("fast-discovery-server")) {
      o.discovery_servers = {fmt::format("127.0.0.1:{}", free_udp_port())};
      if (auto why = config::override_discovery(o.discovery_servers, o.peers, m.discovery)) throw std::logic_error(*why);
      o.start_server = true;
      std::cout << fmt::format("launch: {} trackers: discovery through a server of this launch's own on {} "
                               "(--multicast-discovery keeps multicast)\n",
                               traj->ids.size(), o.discovery_servers.front());
    } else {
      std::cout << fmt::format("launch: {} trackers with multicast discovery: fast-discovery-server (fastdds-tools) is not "
                               "installed, so the start takes long (about a minute at 64)\n", traj->ids.size());
    }
  }
  mission::LaunchSettings& s = l.settings;
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  s.bin_dir = (ec ? fs::path(argv0).parent_path() : self.parent_path()).string();  // siblings
  s.mission_file = o.mission_file;
  s.out_dir = o.out_dir.empty() ? m.out_dir : o.out_dir;
  s.domain = o.domain >= 0 ? o.domain : m.domain_id;
  s.time_scale = o.time_scale;
  s.observers = o.observers;
  s.discovery_servers = o.discovery_servers;
  s.peers = o.peers;
  if (o.start_server) s.own_discovery_server = std::pair{m.discovery.servers.front().address, m.discovery.servers.front().port};
  s.record_mcap = o.record_mcap;
  s.mcap_compression = o.mcap_compression;
  s.relays = m.scenario.relays;
  s.radio = m.scenario.radio.kind != radio::RadioKind::kIdeal;
  s.tracker_ids = traj->ids;
  l.restarts = o.restart_on || (!o.restart_off && m.restart);
  return l;
}

/// Sets the launcher's (and so its children's) scheduling policy; says so when the
/// sandbox forbids it. Returns whether the children run under SCHED_BATCH.
inline bool schedule(Scheduling scheduling, config::TimeMode time) {
  const bool batch = scheduling == Scheduling::kBatch || (scheduling == Scheduling::kAuto && time == config::TimeMode::kLockstep);
  // normal: the policy the launcher was started with (SCHED_OTHER unless chrt said otherwise).
  // A sandbox that forbids the change costs speed, not data: say so and fly on.
  if (const sched_param param{}; batch && sched_setscheduler(0, SCHED_BATCH, &param) != 0) {
    problem(fmt::format("cannot run the processes under SCHED_BATCH ({}): they keep the launcher's policy\n", std::strerror(errno)));
    return false;
  }
  return batch;
}

/// What the mission left for the report: the recorder's summary, every relay's sample
/// verdicts, the figure (drawn unless --no-plots, for a mission that ended normally).
inline mission::LaunchOutcome outcome(const Launch& l, int status, const std::vector<std::string>& died, bool plots, const char* argv0) {
  const auto& m = l.config;
  const fs::path out(l.settings.out_dir);
  mission::LaunchOutcome o;
  std::ifstream f(out / "summary.csv");
  std::string header, line;
  if (std::getline(f, header) && std::getline(f, line)) o.summary = sim::parse_summary_line(line);
  o.step_s = m.scenario.step_s;
  o.relays = m.scenario.relays;
  for (int k = 1; k <= m.scenario.relays; ++k) {  // relay_samples.csv; relay<k>_samples.csv with several
    const fs::path file = out / (sim::relay_namespace(k, m.scenario.relays) + "_samples.csv");
    std::ifstream samples(file);
    std::ostringstream text;
    text << samples.rdbuf();
    o.verdicts.push_back({file.string(), samples ? std::optional<long>(mission::rejected_samples(text.str())) : std::nullopt});
  }
  o.died = died;
  o.status = status;
  if (plots && (status == cli::kExitOk || status == cli::kExitIncomplete) &&
      cli::run_plot(argv0, "experiment_figures.py", {out.string(), m.scenario_id, fmt::format("{}", m.scenario.step_s)})) {
    o.figure = (out / "fig4_trajectories.png").string();
  }
  return o;
}

}  // namespace uavrelay::launch
