// Joining a mission: the options every service takes, the mission loaded and checked, security files, the participant (refusing another run of the same namespace), the protocol check.
#include "service.hpp"

#include <fmt/format.h>
#include <fmt/chrono.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "uavrelay/autopilot/px4.hpp"
#include "uavrelay/build_info/build_info.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/security/identity.hpp"
#include "uavrelay/sim/fleet.hpp"

namespace uavrelay::services {

static_assert(config::limits::kMaxDomainId == transport::kMaxDomainId, "one domain-id range for the loader and the transport");

void add_mission_options(CLI::App& app, MissionOptions& o, const std::string& argv0) {
  o.file = cli::default_data_file(o.file, argv0);
  app.add_option("--config", o.file, "mission YAML")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--domain", o.domain, "DDS domain id (overrides the mission)")->check(CLI::Range(0, config::limits::kMaxDomainId));
  app.add_option("--time-scale", o.time_scale, "real time at this speed-up (overrides the mission's time)")
      ->check(cli::in_range(config::limits::kMinTimeScale, config::limits::kMaxTimeScale));
  auto* server = app.add_option("--discovery-server", o.discovery_servers,
                                "ADDR:PORT of a Fast DDS Discovery Server (repeat for ids 0, 1, ...; overrides the mission's discovery)");
  app.add_option("--peer", o.peers, "ADDR[:PORT] of an initial peer: unicast discovery, no multicast (repeat; overrides the mission's discovery)")
      ->excludes(server);
  app.add_option("--observers", o.observers,
                 "readers outside the mission that must receive every sample (lockstep waits for them; overrides mission.observers)")
      ->check(CLI::Range(0, config::limits::kMaxObservers));
  app.add_option("--announce-protocol", o.announce_protocol, "testing: announce this mission protocol version")
      ->check(CLI::Range(1, 1000))
      ->group("");
}

void apply_discovery_options(const MissionOptions& o, config::Discovery& d) {
  if (auto why = config::override_discovery(o.discovery_servers, o.peers, d)) throw cli::UsageError(*why);
}

transport::DiscoverySettings discovery_settings(const config::Discovery& d) {
  using Mode = transport::DiscoverySettings::Mode;
  transport::DiscoverySettings t;
  t.mode = d.mode == config::DiscoveryMode::kServer  ? Mode::kServer
           : d.mode == config::DiscoveryMode::kPeers ? Mode::kPeers
                                                     : Mode::kMulticast;
  for (const auto& e : d.servers) t.servers.push_back({e.address, e.port});
  for (const auto& e : d.peers) t.peers.push_back({e.address, e.port});
  return t;
}

Mission load_mission(const MissionOptions& o, const std::string& argv0) {
  Mission m;
  m.config = config::load_mission(o.file);
  if (o.domain >= 0) m.config.domain_id = o.domain;
  if (o.time_scale > 0.0) {
    m.config.time = config::TimeMode::kRealTime;
    m.config.time_scale = o.time_scale;
  }
  apply_discovery_options(o, m.config.discovery);
  if (const auto why = config::security_discovery_conflict(m.config)) throw cli::UsageError("--discovery-server: " + *why);
  if (o.announce_protocol > 0) m.protocol = o.announce_protocol;
  if (o.observers >= 0) m.config.observers = o.observers;
  auto trajs = config::build_trajectories(m.config.scenario);
  const auto it = std::find_if(trajs.begin(), trajs.end(), [&](const auto& t) { return t.name == m.config.scenario_id; });
  if (it == trajs.end()) throw std::logic_error("mission scenario not built: " + m.config.scenario_id);  // checked by the loader
  m.run = config::run_settings(m.config, it->step_s, static_cast<std::size_t>(it - trajs.begin()));
  m.trajectory = std::move(*it);
  m.qos_file = m.config.qos_file;
  if (m.qos_file.empty()) m.qos_file = (cli::share_dir(argv0) / "dds" / "uavrelay_qos.xml").string();
  m.topics = transport::Topics(m.config.mission_namespace);
  // The shared topics' histories follow the fleet (issue #33): refused here, before any
  // participant exists, when no history could hold what the fleet puts in flight.
  m.fleet = {m.trajectory.ids.size(), static_cast<std::size_t>(std::max(1, m.run.fleet.relays)),
             m.run.radio.kind != radio::RadioKind::kIdeal, m.config.lockstep_window};
  if (auto why = mission::check_shared_histories(m.fleet)) {
    throw cli::UsageError(fmt::format("{}: {}", m.config.file, *why));
  }
  m.histories = mission::shared_histories(m.fleet);
  m.udp_receive_buffer_bytes = mission::udp_receive_buffer_bytes(m.fleet);
  if (const char* id = std::getenv("UAVRELAY_RUN_ID"); id != nullptr && *id != '\0') {
    m.run_id = id;
  } else {
    std::error_code ec;
    const auto out = std::filesystem::weakly_canonical(std::filesystem::absolute(m.config.out_dir), ec);
    m.run_id = "manual:" + (ec ? m.config.out_dir : out.string());
  }
  return m;
}

std::string security_identity(const std::string& service) {
  // uavrelay-ctl joins as ctl-<pid> (several may run at once): one identity for all.
  return service.rfind("ctl-", 0) == 0 ? "ctl" : service;
}

transport::SecuritySettings security_settings(const std::string& dir, const std::string& identity) {
  const auto f = security::fleet_files(dir, identity);
  const auto now = std::chrono::system_clock::now();
  const auto problems = security::check_identity(f, std::chrono::duration_cast<std::chrono::seconds>(now.time_since_epoch()).count());
  if (!problems.empty()) {
    std::string what;
    for (const auto& pr : problems) what += fmt::format("\n  {}: {}", pr.file.string(), pr.what);
    throw cli::UsageError(fmt::format("DDS Security: identity '{}' in {} cannot join:{}", identity, dir, what));
  }
  const std::int64_t until = security::certificate_not_after(f.certificate);
  spdlog::info("DDS Security on: identity {} ({}), certificate valid until {:%Y-%m-%d}", identity,
               security::certificate_subject(f.certificate), fmt::gmtime(static_cast<std::time_t>(until)));
  return {f.identity_ca.string(), f.certificate.string(), f.private_key.string(),
          f.permissions_ca.string(), f.governance.string(), f.permissions.string()};
}

std::unique_ptr<transport::Participant> join_mission(const Mission& m, const std::string& name) {
  const std::string pname = m.topics.participant(name);
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::string me = fmt::format("run={};protocol={};version={};messages={};mission={};out={};host={};pid={}", m.run_id,
                                     m.protocol, build_info::version(), autopilot::kPx4MessageSet, m.config.file,
                                     m.config.out_dir, host, getpid());
  const auto& d = m.config.discovery;
  if (d.mode != config::DiscoveryMode::kMulticast) {
    std::vector<std::string> where;
    for (const auto& e : d.mode == config::DiscoveryMode::kServer ? d.servers : d.peers) {
      where.push_back(e.port == 0 ? e.address : fmt::format("{}:{}", e.address, e.port));
    }
    spdlog::info("discovery: {} ({}), no multicast", config::to_string(d.mode), fmt::join(where, ", "));
  } else if (const char* env = std::getenv("ROS_DISCOVERY_SERVER"); env != nullptr && *env != '\0') {
    // Fast DDS turns every simple-discovery participant into a client when it is set.
    spdlog::warn("ROS_DISCOVERY_SERVER={} is set: Fast DDS discovers through that server, not by multicast", env);
  }
  transport::SecuritySettings sec;
  if (!m.config.security_dir.empty()) sec = security_settings(m.config.security_dir, security_identity(name));
  std::unique_ptr<transport::Participant> p;
  try {
    p = std::make_unique<transport::Participant>(transport::ParticipantSettings{
        m.config.domain_id, pname, m.qos_file, me, discovery_settings(d), sec, m.udp_receive_buffer_bytes,
        transport::link_settings(m.config.low_bandwidth)});
  } catch (const transport::ProfilesError& e) {
    throw cli::UsageError(e.what());  // a configuration error: status 2
  } catch (const transport::PortsExhaustedError& e) {
    throw cli::UsageError(e.what());  // too many participants on this host and domain: status 2
  }
  for (const auto& w : p->warnings()) spdlog::warn("{}", w);
  // Discovery on a LAN answers a new participant within milliseconds; wait a little
  // for another mission's participant with our name (same namespace, another run).
  const double until = wall_s() + 0.5;
  while (wall_s() < until && !stop_requested().load()) {
    check_protocol(*p, m, name);
    for (const auto& peer : p->peers()) {
      if (peer.name != pname) continue;
      const auto run = peer.user_data.substr(0, peer.user_data.find(';'));
      if (run == "run=" + m.run_id) continue;  // an earlier life of this very service (restart)
      throw cli::UsageError(fmt::format(
          "another mission is running on DDS domain {} with namespace '{}': {} is taken ({}); "
          "choose another domain_id or set a mission namespace",
          m.config.domain_id, m.config.mission_namespace, pname, peer.user_data));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return p;
}


std::vector<std::string> step_reporter_names(const Mission& m) {
  std::vector<std::string> names = sim::relay_names(m.run.fleet.relays);
  names.emplace_back(mission::role_spec(Role::kRecorder).name);
  for (auto id : m.trajectory.ids) names.push_back(transport::tracker_namespace(id));
  if (m.run.radio.kind != radio::RadioKind::kIdeal) names.emplace_back(mission::role_spec(Role::kRadio).name);
  return names;
}

void check_protocol(const transport::Participant& p, const Mission& m, const std::string& self) {
  std::vector<mission::DiscoveredParticipant> seen;
  for (const auto& peer : p.peers()) seen.push_back({peer.name, peer.user_data});
  const auto bad = mission::find_protocol_mismatch(m.topics.participant(""), m.protocol, seen);
  if (!bad) return;
  throw cli::UsageError(fmt::format(
      "{} speaks mission protocol {} (uavrelay {}), but {} on DDS domain {} speaks protocol {}{}: one mission's processes "
      "must run one protocol version; update the older build",
      m.topics.participant(self), m.protocol, build_info::version(), bad->peer, m.config.domain_id, bad->protocol,
      bad->build.empty() ? "" : " (uavrelay " + bad->build + ")"));
}

}  // namespace uavrelay::services
