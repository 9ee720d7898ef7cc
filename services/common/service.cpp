#include "service.hpp"

#include "uavrelay/autopilot/px4.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/sim/fleet.hpp"

#include <fcntl.h>
#include <linux/close_range.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/chrono.h>
#include <fmt/ranges.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "uavrelay/build_info/build_info.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/security/identity.hpp"
#include "uavrelay/sim/run.hpp"

namespace uavrelay::services {

static_assert(config::limits::kMaxDomainId == transport::kMaxDomainId, "one domain-id range for the loader and the transport");
namespace {
std::atomic<bool> g_stop{false};
std::atomic<bool> g_aborted{false};  ///< by an ABORT command
std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}
}  // namespace

const std::atomic<bool>& stop_requested() { return g_stop; }
int signal_exit() {
  return g_aborted.load() ? cli::kExitAborted : mission::kSignalBase + std::max(1, g_signal.load());
}
const char* stop_cause() { return g_aborted.load() ? "abort command" : "signal"; }

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (const char* parent = std::getenv("UAVRELAY_LAUNCHER_PID")) {
    // Stop (SIGTERM) when the launcher dies; if it died before this line, now.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (std::to_string(getppid()) != parent) on_signal(SIGTERM);
  }
}

void setup_logging(const std::string& name) {
  auto logger = spdlog::stderr_color_mt(name);
  // Under uavrelay-launch the launcher puts the name in front of every line.
  logger->set_pattern(std::getenv("UAVRELAY_LAUNCHED") != nullptr ? "%l: %v" : "[%n] %l: %v");
  spdlog::set_default_logger(logger);
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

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
    config::check_radio_time(m.config);
  }
  apply_discovery_options(o, m.config.discovery);
  if (const auto why = config::security_discovery_conflict(m.config)) throw cli::UsageError("--discovery-server: " + *why);
  if (o.announce_protocol > 0) m.protocol = o.announce_protocol;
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
        m.config.domain_id, pname, m.qos_file, me, discovery_settings(d), sec, m.udp_receive_buffer_bytes});
  } catch (const transport::ProfilesError& e) {
    throw cli::UsageError(e.what());  // a configuration error: status 2
  }
  for (const auto& w : p->warnings()) spdlog::warn("{}", w);
  // Discovery on a LAN answers a new participant within milliseconds; wait a little
  // for another mission's participant with our name (same namespace, another run).
  const double until = wall_s() + 0.5;
  while (wall_s() < until && !g_stop.load()) {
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

std::int64_t utc_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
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

mission::StartupWatchSettings startup_watch_settings(Role role) {
  mission::StartupWatchSettings s;
  s.probe_acked_within_s = 10.0;
  s.rejoin_after_s = mission::role_spec(role).rejoin_after_s;
  return s;
}

StartupMatches::StartupMatches(const Mission& m, Role role)
    : on_(!m.config.security_dir.empty()), watch_(wall_s(), startup_watch_settings(role)) {}

namespace {
// This process's arguments as it was started (/proc/self/cmdline).
std::vector<std::string> own_arguments() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  for (std::string a; std::getline(in, a, '\0');) args.push_back(a);
  return args;
}
}  // namespace

void StartupMatches::poll() {
  if (!on_) return;
  std::vector<mission::EndpointState> now;
  now.reserve(endpoints_.size());
  for (const auto& e : endpoints_) now.push_back(e.state());
  const auto v = watch_.poll(wall_s(), now);
  for (const std::size_t i : v.probe) {
    if (!endpoints_[i].probe()) spdlog::error("{}: start probe refused by the middleware", endpoints_[i].topic);
  }
  if (v.settled && !settled_) spdlog::info("secure start: every endpoint matched, every start probe acknowledged");
  settled_ = v.settled;
  const auto& why = v.rejoin;
  if (!why || gave_up_) return;  // after the last rejoin: probes and matches still count
  const char* env = std::getenv("UAVRELAY_REJOINS");
  const int done = env != nullptr ? std::atoi(env) : 0;
  if (done >= kMaxRejoins) {
    spdlog::error("{}, after {} fresh participants: waiting on (Fast DDS 2.9.1 secure start race, docs/security.md)",
                  *why, done);
    gave_up_ = true;
    return;
  }
  spdlog::warn("{}: rejoining with a fresh participant, {} of {} (Fast DDS 2.9.1 secure start race, docs/security.md)",
               *why, done + 1, kMaxRejoins);
  spdlog::default_logger()->flush();
  std::fflush(nullptr);
  const std::vector<std::string> args = own_arguments();
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::setenv("UAVRELAY_REJOINS", std::to_string(done + 1).c_str(), 1);
  // Nothing of this process but its standard streams goes on: sockets, files, the
  // participant's ports are closed by the exec.
  (void)::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
  ::execv("/proc/self/exe", argv.data());
  spdlog::error("cannot re-execute /proc/self/exe: {}; waiting on", std::strerror(errno));
  gave_up_ = true;
}

void leave_by_lease(int status) {
  spdlog::default_logger()->flush();
  std::fflush(nullptr);
  std::_Exit(status);  // no destructors, no atexit: the participant is never deleted, so never announced gone
}

StepReporter::StepReporter(transport::Participant& p, const Mission& m, std::string name)
    : writer_(p.writer<msg::StepDonePubSubType>(m.topics.step_done(), transport::kStepDoneQos, m.step_done_history())), name_(std::move(name)) {}

void StepReporter::done(std::int64_t step) {
  msg::StepDone d;
  d.participant(name_);
  d.step(step);
  if (!writer_.write(d)) spdlog::error("step_done write refused by the middleware (step {})", step);
}

mission::FollowerSettings follower_settings(const Mission& m) {
  mission::FollowerSettings f;
  f.clock_lost_after_s = m.timings().follower_declares_clock_lost_s;
  // Readiness is announced by every participant until the first tick. Above 40
  // participants (more than 36 trackers) it slows down with the fleet, to about 40
  // announcements a second in all at the clock: at 64 trackers 20 a second each (1300 a
  // second of reliable samples) kept the clock's and the relay's discovery from
  // finishing within a minute (docs/performance.md, "Swarm scale").
  const std::size_t reporters = mission::step_reporters(m.fleet);
  if (reporters > 40) f.ready_period_s = 0.05 * static_cast<double>(reporters) / 2.0;
  return f;
}

ControlChannel::ControlChannel(transport::Participant& p, const Mission& m, std::string name)
    : commands_(p.reader<msg::MissionCommandPubSubType>(m.topics.command(), transport::kCommandQos)),
      health_(p.writer<msg::ProcessHealthPubSubType>(m.topics.health(), transport::kHealthQos)),
      started_s_(wall_s()) {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  sample_.participant(std::move(name));
  sample_.host(host);
  sample_.pid(static_cast<std::uint32_t>(getpid()));
  loop_.attach(commands_);
  thread_ = std::thread([this] { run(); });
}

ControlChannel::~ControlChannel() { close(); }

void ControlChannel::close() {
  if (closed_) return;
  closed_ = true;
  bool finished = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    finished = state_ == msg::ProcessHealth_Constants::FINISHED;
  }
  if (!finished) set(msg::ProcessHealth_Constants::STOPPING, "exiting");
  loop_.stop();
  if (thread_.joinable()) thread_.join();
  take_commands();  // one that came in the last moments is still said
  publish();        // the last word, before the participant goes
}

void ControlChannel::take_commands() {
  std::vector<msg::MissionCommand> got;
  try {
    commands_.take(got);
  } catch (const transport::TransportError& e) {
    spdlog::error("mission commands: {}", e.what());
  }
  for (const auto& c : got) {
    namespace K = msg::MissionCommand_Constants;
    const std::string from = fmt::format("from {}{}", c.issuer(), c.reason().empty() ? "" : ": " + c.reason());
    if (c.command() == K::ABORT) {
      spdlog::warn("ABORT command {}: stopping now", from);
      g_aborted = true;
      g_stop = true;
      set(msg::ProcessHealth_Constants::STOPPING, "abort command " + from);
    } else if (c.command() == K::STOP) {
      spdlog::info("STOP command {}", from);
      stop_ = true;
    } else if (c.command() == K::START) {
      spdlog::info("START command {}", from);
      start_ = true;
    } else {
      spdlog::warn("unknown mission command {} {}: ignored", static_cast<int>(c.command()), from);
    }
  }
}

void ControlChannel::set(State state, std::string detail) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (state == state_ && detail == detail_) return;
    state_ = state;
    detail_ = std::move(detail);
  }
  changed_ = true;
}

void ControlChannel::publish() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    sample_.state(state_);
    sample_.detail(detail_);
  }
  sample_.step(step_.load(std::memory_order_relaxed));
  sample_.uptime_s(wall_s() - started_s_);
  sample_.samples_rejected(rejected_.load(std::memory_order_relaxed));
  if (!health_.write(sample_)) spdlog::warn("health sample refused by the middleware");
}

void ControlChannel::run() {
  double next_s = 0.0;
  for (;;) {
    take_commands();
    const double now = wall_s();
    if (changed_.exchange(false) || now >= next_s) {
      publish();
      next_s = now + 1.0;
    }
    // Wake on a command, on a change of state (within 50 ms) and once a second.
    if (!loop_.wait(std::chrono::milliseconds(50))) break;
  }
}

TickSource::TickSource(transport::Participant& p, const Mission& m, StepReporter& reporter, transport::WaitLoop& loop,
                       mission::FollowerSettings settings)
    : reader_(p.reader<msg::ClockTickPubSubType>(m.topics.clock(), transport::kClockQos)),
      participant_(p),
      mission_(m),
      reporter_(reporter),
      loop_(loop),
      follower_(settings, wall_s()),
      settings_lost_s_(settings.clock_lost_after_s) {
  loop_.attach(reader_);
}

void TickSource::watch(StartupMatches& startup) {
  startup_ = &startup;
  startup.need(reader_, 1);
  reporter_.need_clock(startup);
}

void TickSource::drain() {
  std::vector<msg::ClockTick> got;
  reader_.take(got);
  for (const auto& t : got) {
    const mission::Tick tick{t.step(), t.t_s(), t.last(), t.run_id(), t.start_utc_ns()};
    if (!first_) first_ = tick;
    follower_.offer(tick, wall_s());
  }
}

std::optional<mission::Tick> TickSource::next(const std::function<std::size_t()>& idle) {
  for (;;) {
    if (g_stop.load()) {
      spdlog::info("stopped by {} after step {}", stop_cause(), follower_.current_step());
      end_ = signal_exit();
      if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::STOPPING, stop_cause());
      return std::nullopt;
    }
    drain();
    const std::size_t awaited = idle ? idle() : 0;
    const std::int64_t before = follower_.current_step();
    if (startup_ != nullptr && before < 0) startup_->poll();
    if (before < 0) check_protocol(participant_, mission_, reporter_.name());  // until the start: one protocol
    // Alive by its writer's liveliness, or still matched (a starved machine can let a
    // 2 s liveliness lease lapse; a dead clock is also unmatched after the 3 s
    // participant lease).
    const auto n = follower_.poll(wall_s(), reader_.alive_writers() > 0 || reader_.matched() > 0);
    if (n.announce_ready && (!ready_ || ready_()) && (startup_ == nullptr || startup_->settled())) {
      reporter_.done(-1);
      if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::READY);
    }
    switch (n.event) {
      case mission::FollowerEvent::kTick:
        if (control_ != nullptr) {
          if (before < 0) control_->set(msg::ProcessHealth_Constants::RUNNING);
          control_->set_step(before);
        }
        if (before < 0 && n.tick.step > 0) {  // started (or restarted) while the mission flies
          spdlog::info("joined the running mission at step {}", n.tick.step);
        }
        if (before >= 0 && n.tick.step > before + 1) {
          spdlog::warn("rejoined at step {} ({} steps were flown without this process)", n.tick.step, n.tick.step - before - 1);
        }
        return n.tick;
      case mission::FollowerEvent::kFinished:
        end_ = cli::kExitOk;
        if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::FINISHED);
        return std::nullopt;
      case mission::FollowerEvent::kClockLost:
        spdlog::error("the clock is gone (not alive for {:.0f} s) after step {}: aborting", settings_lost_s_, before);
        end_ = cli::kExitAborted;
        if (control_ != nullptr) control_->set(msg::ProcessHealth_Constants::STOPPING, "the clock is gone");
        return std::nullopt;
      case mission::FollowerEvent::kWait: break;
    }
    // Before the first tick: wake on anything (readiness, history). Then: the tick,
    // or the last of what `idle` still waits for, whichever comes first.
    loop_.wait(std::chrono::milliseconds(20), follower_.started() ? std::max<std::size_t>(1, awaited) : 1);
  }
}

int TickSource::end_status(bool count_gaps) const {
  if (end_ == cli::kExitOk && count_gaps && follower_.gaps() > 0) {
    spdlog::warn("{} steps were skipped by this process: completed with incomplete steps", follower_.gaps());
    return cli::kExitIncomplete;
  }
  return end_;
}

estimation::TelemetrySample to_sample(const msg::TrackerTelemetry& m) {
  estimation::TelemetrySample s;
  s.id = m.uav_id();
  s.stamp_s = m.t_s();
  s.position_m = estimation::Vec3(m.position_m()[0], m.position_m()[1], m.position_m()[2]);
  s.velocity_mps = estimation::Vec3(m.velocity_mps()[0], m.velocity_mps()[1], m.velocity_mps()[2]);
  s.accel_mps2 = estimation::Vec3(m.accel_mps2()[0], m.accel_mps2()[1], m.accel_mps2()[2]);
  return s;
}

msg::TrackerTelemetry to_message(const estimation::TelemetrySample& s, std::int64_t step) {
  msg::TrackerTelemetry m;
  transport::to_stamp(s.stamp_s, m.stamp());
  m.t_s(s.stamp_s);
  m.step(step);
  m.uav_id(s.id);
  m.position_m({s.position_m.x(), s.position_m.y(), s.position_m.z()});
  m.velocity_mps({s.velocity_mps.x(), s.velocity_mps.y(), s.velocity_mps.z()});
  m.accel_mps2({s.accel_mps2.x(), s.accel_mps2.y(), s.accel_mps2.z()});
  m.health(msg::TrackerTelemetry_Constants::HEALTH_OK);
  return m;
}

DurableFile::DurableFile(const std::string& path, int sync_every) : sync_every_(sync_every), path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

DurableFile::~DurableFile() {
  // A destructor cannot report: close() is the checked way out; this one only frees the
  // descriptor on an error path that is already failing.
  if (fd_ >= 0) ::close(fd_);
}

void DurableFile::write_line(const std::string& line) {
  std::string l = line;
  if (l.empty() || l.back() != '\n') l.push_back('\n');
  std::size_t off = 0;
  while (off < l.size()) {
    const ssize_t n = ::write(fd_, l.data() + off, l.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    off += static_cast<std::size_t>(n);
  }
  if (++since_sync_ >= sync_every_) {
    sync();
    since_sync_ = 0;
  }
}

void DurableFile::sync() {
  if (::fsync(fd_) != 0) throw std::runtime_error("cannot make " + path_ + " durable (fsync): " + std::strerror(errno));
}

void DurableFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("cannot make " + path_ + " durable (fsync): " + std::strerror(e));
  }
  if (::close(fd) != 0) throw std::runtime_error("cannot close " + path_ + ": " + std::strerror(errno));
}

std::vector<RelayReaders> relay_readers(transport::Participant& p, const Mission& m, transport::WaitLoop& loop) {
  std::vector<RelayReaders> out;
  for (const auto& name : sim::relay_names(m.run.fleet.relays)) {
    out.push_back({name, p.reader<msg::RelayStatePubSubType>(m.topics.relay_state(name), transport::kRelayStateQos),
                   p.reader<msg::TrackerEstimatePubSubType>(m.topics.relay_estimates(name), transport::kRelayOutputQos, m.estimates_history()),
                   p.reader<msg::RelayPlanPubSubType>(m.topics.relay_plan(name), transport::kRelayOutputQos)});
  }
  for (auto& r : out) {  // (attached once the vector no longer moves)
    loop.attach(r.state);
    loop.attach(r.estimates);
    loop.attach(r.plans);
  }
  return out;
}

}  // namespace uavrelay::services
