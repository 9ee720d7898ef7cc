#pragma once
// What every uavrelay service shares: the mission (config + the scenario's
// trajectory and seed), the participant and the refusal of a second mission with the
// same namespace, signal-driven shutdown (and stopping with the launcher), logging,
// following the clock, and the conversions between library types and IDL messages.
// The protocol decisions themselves live in libs/mission.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <optional>
#include <string>
#include <string_view>

#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/mission/startup_watch.hpp"
#include "uavrelay/mission/collector.hpp"
#include "uavrelay/mission/protocol.hpp"
#include "uavrelay/mission/ticks.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/mission/history.hpp"
#include "uavrelay/mission/roles.hpp"
#include "uavrelay/mission/log_level.hpp"
#include "uavrelay/mission/timings.hpp"
#include "uavrelay/transport/participant.hpp"
#include "uavrelay/transport/topics.hpp"
#include "uavrelay_msgs/msg/ClockTickPubSubTypes.h"
#include "uavrelay_msgs/msg/MissionCommandPubSubTypes.h"
#include "uavrelay_msgs/msg/ProcessHealthPubSubTypes.h"
#include "uavrelay_msgs/msg/RelayPlanPubSubTypes.h"
#include "uavrelay_msgs/msg/RelayStatePubSubTypes.h"
#include "uavrelay_msgs/msg/SimTruthPubSubTypes.h"
#include "uavrelay_msgs/msg/StepDonePubSubTypes.h"
#include "uavrelay_msgs/msg/TrackerEstimatePubSubTypes.h"
#include "uavrelay_msgs/msg/TrackerTelemetryPubSubTypes.h"

namespace uavrelay::services {

namespace msg = uavrelay_msgs::msg;

/// The mission as one service sees it.
struct Mission {
  config::MissionConfig config;
  mobility::Trajectory trajectory;  ///< the scenario's trajectory (truth for simulation)
  sim::RunSettings run;             ///< the engine's settings (config::run_settings): relay, sensors, noise seed
  std::string qos_file;             ///< resolved
  transport::Topics topics;         ///< this mission's topic names (its namespace)
  std::string run_id;               ///< who runs it: the launcher's id, or manual:<out dir>
  /// The depths the fleet needs on its shared topics (mission::shared_histories, from the
  /// trackers, relays, radio and the configured lockstep window).
  mission::FleetShape fleet;  ///< trackers, relays, radio, lockstep window (load_mission)
  mission::SharedHistories histories;
  int udp_receive_buffer_bytes = 0;  ///< mission::udp_receive_buffer_bytes (0: the kernel's default)
  int protocol = mission::kProtocolVersion;  ///< announced in discovery (--announce-protocol: tests only)
  [[nodiscard]] transport::History step_done_history() const { return {histories.step_done}; }
  [[nodiscard]] transport::History estimates_history() const { return {histories.relay_estimates}; }
  [[nodiscard]] transport::History health_history() const { return {histories.health}; }
  [[nodiscard]] bool lockstep() const { return config.time == config::TimeMode::kLockstep; }
  /// Wall seconds per step.
  [[nodiscard]] double period_s() const { return trajectory.step_s / config.time_scale; }
  /// Every wait of the protocol, from the lease (mission/timings.hpp: their order).
  [[nodiscard]] mission::ProtocolTimings timings() const {
    return mission::ProtocolTimings::from_lease(config.lease_s, lockstep(), period_s());
  }
};

/// The command-line options every service shares.
struct MissionOptions {
  std::string file = "configs/missions/paper.yaml";  ///< found in the checkout or the installed share/
  int domain = -1;          ///< >= 0 overrides the mission's domain id
  double time_scale = 0.0;  ///< > 0: real time at this speed-up (overrides the mission's time)
  std::vector<std::string> discovery_servers;  ///< ADDR:PORT each: server discovery (overrides the mission)
  std::vector<std::string> peers;              ///< ADDR[:PORT] each: unicast peers (overrides the mission)
  int announce_protocol = 0;                   ///< testing: announce this protocol version instead of ours
  int observers = -1;                          ///< >= 0 overrides mission.observers
};
/// The flags' discovery over the mission's (UsageError naming the flag when one is bad).
void apply_discovery_options(const MissionOptions& options, config::Discovery& discovery);
/// The transport's form of a mission's discovery.
[[nodiscard]] transport::DiscoverySettings discovery_settings(const config::Discovery& discovery);
void add_mission_options(CLI::App& app, MissionOptions& options, const std::string& argv0);

/// Loads the mission file and applies the options. Throws config::ConfigError (exit 2).
Mission load_mission(const MissionOptions& options, const std::string& argv0);

/// This host's UTC time, nanoseconds since the Unix epoch (dates: the mission's start,
/// recordings).
[[nodiscard]] std::int64_t utc_now_ns();

/// The processes of a mission that report steps (trackers, relays, the recorder, the
/// radio when simulated), by the names they report with; the clock is the rest.
[[nodiscard]] std::vector<std::string> step_reporter_names(const Mission& m);

/// Throws cli::UsageError (status 2) naming both versions when a participant of this
/// mission's namespace speaks another mission protocol (mission/protocol.hpp). Every
/// process calls it until its mission starts: at the join, and while it waits.
void check_protocol(const transport::Participant& p, const Mission& m, const std::string& self);

/// SIGINT / SIGTERM (or an ABORT command) set this flag; loops poll it.
const std::atomic<bool>& stop_requested();
/// An ABORT command: stop as on a signal, with status 4 (signal_exit()).
void request_abort();
/// The exit status for such a stop: 128 + the signal (130 for Ctrl-C), or 4 (aborted)
/// after an ABORT command.
int signal_exit();
/// What stopped this process, for its last log line ("signal", "abort command").
const char* stop_cause();
/// A mission's normal end for this process (status 0 or 3, its last step done, every
/// file closed, its writers flushed): ends the process now with `status`, without
/// tearing down its DDS participant, so that it leaves the domain by lease (3 s) instead
/// of announcing it. Why: when a whole swarm ends at once, every survivor receives a
/// burst of participant removals (DATA(p[UD])), and Fast DDS 2.9.1 (Debian's build keeps
/// assertions) races such a removal against the same peer's lease timer
/// (PDP::remove_remote_participant clears the proxy that check_remote_participant_liveliness
/// asserts on): a survivor aborted with SIGABRT in 1 of 16 runs at 32 trackers and 2 of 4
/// at 64. A removal by lease runs in the lease timer's own thread and cannot race.
/// Nothing of the caller's scope is destroyed: close files first. Signals (Ctrl-C) and
/// failures keep the clean teardown (peers notice at once).
[[noreturn]] void leave_by_lease(int status);
/// Signal handlers; under uavrelay-launch also "stop when the launcher dies"
/// (PR_SET_PDEATHSIG), so a killed launcher leaves no orphans.
void install_signal_handlers();

/// spdlog on stderr, pattern "[name] level: message".
void setup_logging(const std::string& name);

/// Wall clock (services may read it; libraries may not).
double wall_s();

/// The participant of service `name` ("relay", "tracker2") of this mission. Refuses
/// (cli::UsageError, exit 2) when another mission's participant of the same name is
/// on the domain: same namespace, different run (it names the one running).
std::unique_ptr<transport::Participant> join_mission(const Mission& m, const std::string& name);
/// The DDS Security identity a service joins with (its name; every uavrelay-ctl is "ctl").
[[nodiscard]] std::string security_identity(const std::string& service);
/// The files of `identity` in the fleet directory `dir`, checked (security::check_identity,
/// now): a problem is a usage error (status 2) naming each file and what is wrong.
[[nodiscard]] transport::SecuritySettings security_settings(const std::string& dir, const std::string& identity);

/// This process's part of the mission's control plane, on a thread of its own: takes
/// commands from rt/[<ns>/]mission/command and publishes its health on
/// rt/[<ns>/]mission/health every second and at once on each change of state. ABORT
/// stops the process like a signal, with status 4; STOP and START are the clock's.
/// set() and set_step() are cheap (atomics), called from the service's own loop.
class ControlChannel {
 public:
  using State = std::uint8_t;  ///< msg::ProcessHealth_Constants
  ControlChannel(transport::Participant& p, const Mission& m, std::string name);
  ~ControlChannel();
  ControlChannel(const ControlChannel&) = delete;
  ControlChannel& operator=(const ControlChannel&) = delete;
  /// Stops the channel's thread, says any command still waiting and publishes the last
  /// health sample (also done by the destructor; call it before leave_by_lease, which
  /// runs no destructor). Idempotent.
  void close();
  void set(State state, std::string detail = "");
  void set_step(std::int64_t step) { step_.store(step, std::memory_order_relaxed); }
  void set_rejected(std::uint32_t n) { rejected_.store(n, std::memory_order_relaxed); }
  [[nodiscard]] bool stop_commanded() const { return stop_.load(); }
  /// The health writer (declared observers read health too; written by the channel's thread).
  [[nodiscard]] transport::Writer<msg::ProcessHealthPubSubType>& health_writer() { return health_; }
  [[nodiscard]] bool start_commanded() const { return start_.load(); }

 private:
  void run();
  void publish();
  void take_commands();  ///< logs and acts on every command waiting
  bool closed_ = false;
  transport::Reader<msg::MissionCommandPubSubType> commands_;
  transport::Writer<msg::ProcessHealthPubSubType> health_;
  transport::WaitLoop loop_;
  msg::ProcessHealth sample_;
  double started_s_;
  std::mutex mutex_;  ///< state_ and detail_
  State state_ = 0;
  std::string detail_;
  std::atomic<bool> changed_{true}, start_{false}, stop_{false};
  std::atomic<std::int64_t> step_{-1};
  std::atomic<std::uint32_t> rejected_{0};
  std::thread thread_;
};

/// How long each role waits before rejoining. A participant pair that matches nothing
/// leaves both sides short; the one that rejoins first usually fixes it for both, so
/// the roles wait in turn: trackers 10 s, the relay 14, the recorder 18 (it reads
/// from everyone), the clock 24 (a fresh participant takes a few seconds to match). Probes: 10 s for every role.
using mission::Role;
mission::StartupWatchSettings startup_watch_settings(Role role);

/// Secure missions only: the endpoints a process needs matched before the mission
/// starts (the lockstep protocol's), and proof that its writers' streams work. Fast
/// DDS 2.9.1 with DDS Security loses a stream in some secure starts (docs/security.md,
/// "Known limits"): a participant pair that matches nothing, or a reader matched to a
/// writer whose keys it never got. So each writer here writes a start probe once its
/// readers matched (transport::kProbeStep; readers drop it), and the process reports
/// ready only when every endpoint has its peers and every probe was acknowledged.
/// When an endpoint stays short of its peers (for its role's wait), or a probe
/// unacknowledged for 10 s, before the first tick (mission::StartupWatch), the process re-executes
/// itself: same pid and arguments (the launcher and systemd see nothing), a new
/// participant. At most kMaxRejoins times (UAVRELAY_REJOINS counts them); then it
/// never reports ready and the clock's start timeout says who is missing. Without
/// security every start matches, and a peer that is missing is that timeout's to
/// report: the watch is off and settled() always true.
class StartupMatches {
 public:
  static constexpr int kMaxRejoins = 3;
  StartupMatches(const Mission& m, Role role);
  /// `endpoint` (a transport::Writer or Reader, held by reference: it must outlive
  /// this) needs at least `peers` matched; a writer also its probe acknowledged.
  template <class E>
  void need(E& endpoint, int peers) {
    if (!on_) return;
    constexpr bool kProbed = requires { endpoint.probe(); };
    watch_.add(endpoint.topic(), peers, kProbed);
    Endpoint e;
    e.state = [&endpoint] {
      mission::EndpointState s{endpoint.matched(), true};
      if constexpr (kProbed) s.acked = endpoint.acked();
      return s;
    };
    if constexpr (kProbed) e.probe = [&endpoint] { return endpoint.probe(); };
    e.topic = endpoint.topic();
    endpoints_.push_back(std::move(e));
  }
  /// Checks now and writes the probes due; re-executes this process (does not return)
  /// when it should rejoin.
  void poll();
  /// Every endpoint matched and every probe acknowledged at the last poll().
  [[nodiscard]] bool settled() const { return !on_ || settled_; }

 private:
  struct Endpoint {
    std::function<mission::EndpointState()> state;
    std::function<bool()> probe;
    std::string topic;
  };
  bool on_;
  bool gave_up_ = false;
  bool settled_ = false;
  mission::StartupWatch watch_;
  std::vector<Endpoint> endpoints_;
};

/// Publishes StepDone{name, step}; logs a refused write.
class StepReporter {
 public:
  StepReporter(transport::Participant& p, const Mission& m, std::string name);
  void done(std::int64_t step);
  /// The clock must read these reports before the mission starts.
  void need_clock(StartupMatches& startup) { startup.need(writer_, 1); }
  /// The reports' writer (declared observers read the step reports too).
  [[nodiscard]] transport::Writer<msg::StepDonePubSubType>& writer() { return writer_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  transport::Writer<msg::StepDonePubSubType> writer_;
  std::string name_;
};

/// Follows the clock (mission::TickFollower over the clock topic). `idle` runs on
/// every wake-up: the caller drains its other readers there, so no condition stays
/// triggered and nothing busy-waits.
class Observers;

class TickSource {
 public:
  TickSource(transport::Participant& p, const Mission& m, StepReporter& reporter, transport::WaitLoop& loop,
             mission::FollowerSettings settings);
  /// Blocks (waiting on the loop) until the next step; nullopt once the mission is
  /// over for this process: the last tick, a dead clock or a signal (logged here;
  /// end_status() says which). `idle` runs on every wake-up and returns how many
  /// samples the caller still waits for besides the tick (0: just the tick), so the
  /// loop can sleep through the arrivals it could not act on.
  std::optional<mission::Tick> next(const std::function<std::size_t()>& idle);
  /// After next() returned nullopt: 0 finished, 3 finished but steps were skipped
  /// (this process was paused or too far behind; `count_gaps`), 4 the clock died,
  /// 128 + n a signal.
  [[nodiscard]] int end_status(bool count_gaps) const;
  /// Takes waiting ticks without blocking (call from `idle` of other waits).
  void drain();
  /// Announce readiness only while `ready` holds (the relay: its VOLATILE writers
  /// matched the recorder, so step 0's estimates are not published into the void).
  void ready_when(std::function<bool()> ready) { ready_ = std::move(ready); }
  /// Health follows the ticks: READY while announcing, RUNNING with the step, then
  /// FINISHED or STOPPING.
  void report_to(ControlChannel& control) { control_ = &control; }
  /// Polls `startup` on every wake-up until the first tick; the ticks and this
  /// process's reports are among what it needs.
  void watch(StartupMatches& startup);
  /// Announce readiness only once the declared observers are there (observers.hpp).
  void observe(Observers& observers) { observers_ = &observers; }
  [[nodiscard]] const mission::TickFollower& follower() const { return follower_; }
  /// The first tick this process received (its run id and start time are the run's).
  [[nodiscard]] const std::optional<mission::Tick>& first_tick() const { return first_; }

 private:
  transport::Reader<msg::ClockTickPubSubType> reader_;
  const transport::Participant& participant_;
  const Mission& mission_;
  std::optional<mission::Tick> first_;
  StepReporter& reporter_;
  transport::WaitLoop& loop_;
  mission::TickFollower follower_;
  std::function<bool()> ready_;
  ControlChannel* control_ = nullptr;
  StartupMatches* startup_ = nullptr;
  Observers* observers_ = nullptr;
  double settings_lost_s_;
  mission::FollowEnd end_ = mission::FollowEnd::kFinished;
  int signal_status_ = 0;
};

/// A step's message: its header stamp and mission time `t_s`, and its step.
template <class Message>
void stamp_step(Message& m, double t_s, std::int64_t step) {
  transport::to_stamp(t_s, m.stamp());
  m.t_s(t_s);
  m.step(step);
}

/// A line a library class said through its ports, logged at its level.
void log_at(mission::LogLevel level, const std::string& line);

/// A service's way out: commands still waiting said and the last health sample out, the
/// writers flushed (a warning names `what` a reader did not acknowledge). A mission's
/// normal end (0 or 3) leaves the domain by lease and does not return (leave_by_lease:
/// close files first); any other status is returned.
/// `observers`: its declared observers' bookkeeping; undeclared ones are said first.
int finish(transport::Participant& p, ControlChannel& control, const Observers& observers, int status, const char* what);

/// Follower settings of a mission: the clock is lost after 4 leases + 5 s unseen.
mission::FollowerSettings follower_settings(const Mission& m);

// Conversions (exact: doubles are carried unchanged).
estimation::TelemetrySample to_sample(const msg::TrackerTelemetry& m);
msg::TrackerTelemetry to_message(const estimation::TelemetrySample& s, std::int64_t step);
/// What the recorder and the view read, as the mission classes take it (`relay`: its name).
mission::TruthIn to_truth_in(const msg::SimTruth& m);
mission::RelayStateIn to_state_in(const std::string& relay, const msg::RelayState& m);
mission::EstimateIn to_estimate_in(const std::string& relay, const msg::TrackerEstimate& m);

/// A text file whose every line reaches the kernel as it is written (a crash of the
/// writer loses at most the line in flight) and is fsync'ed every `sync_every` lines
/// and at close (a crash of the machine loses at most those). A failed write, fsync or
/// close throws std::runtime_error naming the file: call close() on the way out (the
/// destructor, which cannot report, only frees the descriptor).
class DurableFile {
 public:
  explicit DurableFile(const std::string& path, int sync_every = 256);
  ~DurableFile();
  DurableFile(const DurableFile&) = delete;
  DurableFile& operator=(const DurableFile&) = delete;
  void write_line(const std::string& line);  ///< `line` without or with its '\n'
  void close();

 private:
  void sync();

  int fd_ = -1;
  int sync_every_;
  int since_sync_ = 0;
  std::string path_;
};

/// What the recorder and the viewer read of one relay: its state, estimates and plans
/// (rt/[<ns>/]<relay>/...), attached to `loop`.
struct RelayReaders {
  std::string name;  ///< "relay", "relay2"
  transport::Reader<msg::RelayStatePubSubType> state;
  transport::Reader<msg::TrackerEstimatePubSubType> estimates;
  transport::Reader<msg::RelayPlanPubSubType> plans;
};
/// One RelayReaders per relay of the mission (sim::relay_names), relay 1 first.
std::vector<RelayReaders> relay_readers(transport::Participant& p, const Mission& m, transport::WaitLoop& loop);

}  // namespace uavrelay::services
