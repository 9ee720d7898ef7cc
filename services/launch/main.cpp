// uavrelay-launch: starts one process per UAV plus the clock and the recorder,
// prefixes every child's log lines with its name and forwards Ctrl-C. A UAV process
// (tracker, relay) that dies is logged and, with the restart policy, started again
// with back-off while the mission flies on; the infrastructure (clock, recorder, the
// simulated radio) dying aborts the mission (status 4). Its children stop when it
// dies. At the end it prints the connectivity summary and the mission's exit status.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <optional>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/cli/plot.hpp"
#include "uavrelay/mission/roles.hpp"
#include "uavrelay/mission/supervisor.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/report.hpp"

extern char** environ;

using namespace uavrelay;
namespace fs = std::filesystem;

namespace {

volatile sig_atomic_t g_interrupted = 0;
extern "C" void on_signal(int) { g_interrupted = 1; }

struct Child {
  Child(std::string n, std::vector<std::string> a, bool u, bool s = false)
      : name(std::move(n)), argv(std::move(a)), uav(u), server(s) {}
  std::string name;
  std::vector<std::string> argv;
  bool uav;             ///< a UAV process (restartable); otherwise infrastructure
  bool server;          ///< runs until stopped (the discovery server): stopped when the mission is over
  pid_t pid = -1;
  int out_fd = -1;
  std::string buffer;  ///< partial line
  bool running = false;
  int status = 0;
};

// This launch's identity: restarted children keep it, another mission has another.
const std::string& run_id() {
  static const std::string id = [] {
    std::random_device rd;
    return fmt::format("launch-{:08x}{:08x}-{}", rd(), rd(), getpid());
  }();
  return id;
}

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// How the children are scheduled (--scheduling). A lockstep mission is a throughput job:
// its processes hand each step's samples to one another, and under SCHED_OTHER every
// hand-off lets the woken reader preempt the writer (wake-up preemption), which on a
// few cores more than doubles the context switches. SCHED_BATCH tasks never preempt on
// wake-up: the writer runs on to its next wait (docs/performance.md). Real time keeps
// the launcher's own policy: there a sample's latency matters, not the wall time.
// Children inherit the launcher's policy (glibc's posix_spawn does not apply
// POSIX_SPAWN_SETSCHEDULER here), so the launcher sets its own; it only polls pipes.
enum class Scheduling { kAuto, kBatch, kNormal };

void spawn(Child& c) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);  // own process group: Ctrl-C reaches only us, we forward it
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  std::vector<char*> args;
  for (auto& a : c.argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<std::string> env_store;
  for (char** e = environ; *e != nullptr; ++e) env_store.emplace_back(*e);
  env_store.emplace_back("UAVRELAY_LAUNCHED=1");  // children log without their own name prefix
  env_store.emplace_back("UAVRELAY_LAUNCHER_PID=" + std::to_string(getpid()));  // they stop when we die
  env_store.emplace_back("UAVRELAY_RUN_ID=" + run_id());  // restarts are the same run
  std::vector<char*> env;
  for (auto& e : env_store) env.push_back(e.data());
  env.push_back(nullptr);
  const int rc = posix_spawnp(&c.pid, args[0], &fa, &attr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw std::runtime_error("cannot start " + c.argv[0] + ": " + std::strerror(rc));
  }
  c.out_fd = fds[0];
  fcntl(c.out_fd, F_SETFL, fcntl(c.out_fd, F_GETFL) | O_NONBLOCK);
  c.running = true;
}

// Reads what a child wrote and prints complete lines with its name in front.
// What went wrong goes to stderr (after what stdout holds so far, so a log of both
// keeps the order); progress, children's output and the summary go to stdout.
void problem(const std::string& line) {
  std::cout.flush();
  std::cerr << line << std::flush;
}

void pump(Child& c, std::size_t width, bool flush_partial) {
  char buf[4096];
  for (;;) {
    const ssize_t n = c.out_fd >= 0 ? read(c.out_fd, buf, sizeof buf) : 0;
    if (n > 0) {
      c.buffer.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0 && c.out_fd >= 0) {
      close(c.out_fd);
      c.out_fd = -1;
    }
    break;
  }
  std::size_t pos;
  while ((pos = c.buffer.find('\n')) != std::string::npos) {
    std::cout << fmt::format("{:<{}} | {}\n", c.name, width, c.buffer.substr(0, pos));
    c.buffer.erase(0, pos + 1);
  }
  if (flush_partial && !c.buffer.empty()) {
    std::cout << fmt::format("{:<{}} | {}\n", c.name, width, c.buffer);
    c.buffer.clear();
  }
  std::cout.flush();
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exit {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {}", WTERMSIG(status));
  return "stopped";
}

int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return mission::kSignalBase + WTERMSIG(status);
  return cli::kExitFailure;
}

}  // namespace

namespace {
// Above this many trackers the launch discovers through a discovery server of its own.
constexpr std::size_t kServerAboveTrackers = 32;

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    if (!d.empty() && ::access((fs::path(d) / program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// A UDP port on 127.0.0.1 that nobody has bound now (the kernel's choice).
int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error(std::string("no free UDP port on 127.0.0.1: ") + std::strerror(errno));
  return ntohs(a.sin_port);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Launch a mission: recorder, relay, one tracker per UAV and the clock, as separate processes.",
               "uavrelay-launch"};
  std::string mission_file = cli::default_data_file("configs/missions/paper.yaml", argv[0]);
  std::string out_dir;
  int domain = -1;
  double time_scale = 0.0;
  bool no_plots = false;
  bool record_mcap = false;
  bool restart_on = false, restart_off = false;
  std::vector<std::string> inject;
  std::vector<std::string> discovery_servers, peers;
  bool start_server = false, multicast_discovery = false;
  Scheduling scheduling = Scheduling::kAuto;
  app.add_option("mission", mission_file, "mission YAML")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output directory (default: the mission's out)");
  app.add_option("--domain", domain, "DDS domain id (overrides the mission)")->check(CLI::Range(0, config::limits::kMaxDomainId));
  app.add_option("--time-scale", time_scale, "run in real time at this speed-up instead of lockstep")
      ->check(cli::in_range(config::limits::kMinTimeScale, config::limits::kMaxTimeScale));
  app.add_flag("--no-plots", no_plots, "skip the trajectory PNG");
  app.add_flag("--mcap", record_mcap, "also record the mission's topics into <out>/mission.mcap (Foxglove, rosbag2: docs/viewing.md)");
  auto* on = app.add_flag("--restart", restart_on, "restart a UAV process that dies (default: the mission's restart key, on-failure)");
  app.add_flag("--no-restart", restart_off, "never restart a UAV process")->excludes(on);
  auto* server_opt = app.add_option("--discovery-server", discovery_servers,
                 "ADDR:PORT of a Fast DDS Discovery Server for every process (repeat for ids 0, 1, ...; overrides the mission)");
  app.add_option("--peer", peers, "ADDR[:PORT] of an initial peer for every process: unicast discovery (repeat; overrides the mission)")
      ->excludes(server_opt);
  app.add_flag("--start-discovery-server", start_server,
               "start fast-discovery-server (id 0) on the first discovery server's address and port, stop it at the end");
  app.add_flag("--multicast-discovery", multicast_discovery,
               fmt::format("keep the mission's multicast discovery above {} trackers (default there: a discovery server of "
                           "the launch's own on 127.0.0.1, started and stopped with the mission)",
                           kServerAboveTrackers));
  app.add_option("--scheduling", scheduling,
                 "auto (batch in lockstep, normal in real time), batch (SCHED_BATCH: fewer context switches) "
                 "or normal (the policy the launcher runs under)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, Scheduling>{
          {"auto", Scheduling::kAuto}, {"batch", Scheduling::kBatch}, {"normal", Scheduling::kNormal}}))
      ->default_str("auto");
  app.add_option("--child-args", inject, "testing: NAME=ARGS appended to one child's first command line")->group("");
  return cli::run_cli(app, argc, argv, [&] {
    config::MissionConfig m = config::load_mission(mission_file);
    if (time_scale > 0.0) {
      m.time = config::TimeMode::kRealTime;
      config::check_radio_time(m);  // a simulated radio flies in lockstep only
    }
    if (auto why = config::override_discovery(discovery_servers, peers, m.discovery)) throw cli::UsageError(*why);
    if (auto why = config::security_discovery_conflict(m)) throw cli::UsageError("--discovery-server: " + *why);
    if (start_server && m.discovery.mode != config::DiscoveryMode::kServer) {
      throw cli::UsageError("--start-discovery-server needs server discovery (mission.discovery: server or --discovery-server)");
    }
    // Tracker ids come from the scenario (build it once, here).
    auto trajs = config::build_trajectories(m.scenario);
    const auto traj = std::find_if(trajs.begin(), trajs.end(), [&](const auto& t) { return t.name == m.scenario_id; });
    // A large fleet on one host: every participant discovering every other by multicast
    // is quadratic and saturates two cores (at 64 trackers: ready after 38-60 s and
    // 26 steps/s; with a server 5 s and 96; docs/performance.md, "Swarm scale").
    if (!multicast_discovery && m.discovery.mode == config::DiscoveryMode::kMulticast && m.security_dir.empty() &&
        traj->ids.size() > kServerAboveTrackers) {
      if (on_path("fast-discovery-server")) {
        discovery_servers = {fmt::format("127.0.0.1:{}", free_udp_port())};
        if (auto why = config::override_discovery(discovery_servers, peers, m.discovery)) throw std::logic_error(*why);
        start_server = true;
        std::cout << fmt::format("launch: {} trackers: discovery through a server of this launch's own on {} "
                                 "(--multicast-discovery keeps multicast)\n",
                                 traj->ids.size(), discovery_servers.front());
      } else {
        std::cout << fmt::format("launch: {} trackers with multicast discovery: fast-discovery-server (fastdds-tools) is not "
                                 "installed, so the start takes long (about a minute at 64)\n", traj->ids.size());
      }
    }
    const std::string out = out_dir.empty() ? m.out_dir : out_dir;
    const int dom = domain >= 0 ? domain : m.domain_id;
    const bool restarts = restart_on || (!restart_off && m.restart);
    std::error_code ec;
    const fs::path self = fs::canonical("/proc/self/exe", ec);
    const fs::path bin = ec ? fs::path(argv[0]).parent_path() : self.parent_path();  // siblings
    const auto common = [&](std::vector<std::string> a) {
      a.insert(a.end(), {"--config", mission_file, "--domain", std::to_string(dom)});
      if (time_scale > 0.0) a.insert(a.end(), {"--time-scale", fmt::format("{}", time_scale)});
      for (const auto& e : discovery_servers) a.insert(a.end(), {"--discovery-server", e});
      for (const auto& e : peers) a.insert(a.end(), {"--peer", e});
      return a;
    };
    std::vector<Child> children;
    if (start_server) {
      const auto& first = m.discovery.servers.front();
      children.emplace_back("discovery",
                            std::vector<std::string>{"fast-discovery-server", "-i", "0", "-l", first.address, "-p",
                                                     std::to_string(first.port)},
                            false, true);
    }
    // Names, executables and kinds from the role table (mission/roles.hpp).
    using mission::Role;
    const auto binary = [&](Role r) { return (bin / std::string(mission::role_spec(r).binary)).string(); };
    const auto add = [&](Role r, std::string name, const std::vector<std::string>& child_argv) {
      children.emplace_back(std::move(name), common(child_argv), mission::role_spec(r).uav);
    };
    std::vector<std::string> recorder{binary(Role::kRecorder), "--out", out};
    if (record_mcap) recorder.insert(recorder.end(), {"--mcap", "mission.mcap"});
    add(Role::kRecorder, std::string(mission::role_spec(Role::kRecorder).name), recorder);
    // One process per relay (relay.count K): "relay", or relay1..relayK, each with its own
    // restart policy (a UAV process).
    for (int k = 1; k <= m.scenario.relays; ++k) {
      std::vector<std::string> a{binary(Role::kRelay), "--out", out};
      if (m.scenario.relays > 1) a.insert(a.end(), {"--relay-index", std::to_string(k)});
      add(Role::kRelay, sim::relay_namespace(k, m.scenario.relays), a);
    }
    // The simulated radio (network.radio other than ideal): infrastructure, as the recorder.
    if (m.scenario.radio.kind != radio::RadioKind::kIdeal) {
      add(Role::kRadio, std::string(mission::role_spec(Role::kRadio).name), {binary(Role::kRadio)});
    }
    for (auto id : traj->ids) {
      add(Role::kTracker, std::string(mission::role_spec(Role::kTracker).name) + std::to_string(id),
          {binary(Role::kTracker), "--id", std::to_string(id)});
    }
    add(Role::kClock, std::string(mission::role_spec(Role::kClock).name), {binary(Role::kClock)});
    std::vector<std::vector<std::string>> restart_argv;  // without the test-only injected arguments
    for (const auto& c : children) restart_argv.push_back(c.argv);
    for (const auto& spec : inject) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos) throw CLI::ValidationError("--child-args", "expected NAME=ARGS");
      std::istringstream words(spec.substr(eq + 1));
      for (auto& c : children) {
        if (c.name != spec.substr(0, eq)) continue;
        for (std::string w; words >> w;) c.argv.push_back(w);
      }
    }
    std::size_t width = 0;
    for (const auto& c : children) width = std::max(width, c.name.size());

    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    bool batch = scheduling == Scheduling::kBatch ||
                 (scheduling == Scheduling::kAuto && m.time == config::TimeMode::kLockstep);
    // normal: the policy the launcher was started with (SCHED_OTHER unless chrt said otherwise).
    // A sandbox that forbids the change costs speed, not data: say so and fly on.
    if (const sched_param param{}; batch && sched_setscheduler(0, SCHED_BATCH, &param) != 0) {
      problem(fmt::format("cannot run the processes under SCHED_BATCH ({}): they keep the launcher's policy\n",
                          std::strerror(errno)));
      batch = false;
    }
    std::cout << fmt::format("launching {} processes on DDS domain {} ({} trackers, {}{} F={} R={:g} km, scheduling {}), outputs in {}\n",
                             children.size(), dom, traj->ids.size(),
                             m.scenario.relays > 1 ? fmt::format("{} relays, ", m.scenario.relays) : std::string(),
                             sim::to_string(m.algorithm), m.horizon, m.range_m / 1000.0,
                             batch ? "batch" : "normal", out);
    for (auto& c : children) spawn(c);

    // The policy (restarts, back-off, stop and abort, the exit status) is
    // mission::Supervisor's; this loop runs the processes and carries out its actions.
    std::vector<mission::SupervisedChild> supervised;
    for (const auto& c : children) supervised.push_back({c.name, c.uav, c.server});
    mission::Supervisor supervisor(supervised, {restarts, m.restart_limit});
    for (std::size_t ci = 0; ci < children.size(); ++ci) supervisor.started(ci);
    const auto carry_out = [&](const std::vector<mission::SupervisorAction>& actions) {
      using Kind = mission::SupervisorAction::Kind;
      for (const auto& a : actions) {
        Child& c = children[a.child];
        switch (a.kind) {
          case Kind::kSay: problem(a.text); break;
          case Kind::kSpawn:
            c.argv = restart_argv[a.child];
            spawn(c);
            supervisor.started(a.child);
            break;
          case Kind::kSignalAll:
            for (auto& x : children) {
              if (x.running) kill(x.pid, a.signal);
            }
            break;
          case Kind::kStopServers:
            for (auto& x : children) {
              if (x.server && x.running) kill(x.pid, a.signal);
            }
            break;
          case Kind::kKill:
            if (c.running) kill(c.pid, a.signal);
            break;
        }
      }
    };
    while (!supervisor.done()) {
      std::vector<pollfd> fds;
      for (auto& c : children)
        if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
      if (!fds.empty()) poll(fds.data(), fds.size(), 50);
      else std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (auto& c : children) pump(c, width, false);
      for (std::size_t ci = 0; ci < children.size(); ++ci) {
        Child& c = children[ci];
        int status = 0;
        if (!c.running || waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
        c.running = false;
        c.status = status;
        pump(c, width, true);
        carry_out(supervisor.exited(ci, exit_code(status), describe_status(status), now_s()));
      }
      if (g_interrupted) carry_out(supervisor.interrupted(now_s()));
      carry_out(supervisor.tick(now_s()));
    }
    for (auto& c : children) pump(c, width, true);
    const int result = supervisor.result();
    const std::vector<std::string>& died = supervisor.died();
    // The connectivity summary, from the recorder's summary.csv.
    std::ifstream f(fs::path(out) / "summary.csv");
    std::string header, line;
    std::optional<sim::SummaryRow> row;
    if (std::getline(f, header) && std::getline(f, line)) row = sim::parse_summary_line(line);
    if (row) {
      const auto& t = row->totals;
      const double steps = static_cast<double>(t.steps), graph = static_cast<double>(t.graph_connected_steps),
                   star = static_cast<double>(t.star_connected_steps), graph_f = static_cast<double>(t.graph_feasible_steps),
                   star_f = static_cast<double>(t.star_feasible_steps);
      const double step_s = m.scenario.step_s;
      std::cout << fmt::format(
          "\nconnectivity summary: scenario {}, {} F={}, R = {:g} km, {:.0f} steps ({:.1f} min), recording {}\n"
          "  network connected (multi-hop): {:.1f} min = {:.1f} % of the run, {:.1f} % of the {:.1f} min it could be\n"
          "  star (single-hop):             {:.1f} min = {:.1f} % of the run, bound {:.1f} min\n",
          row->scenario, row->algorithm, row->horizon, row->range_m / 1000.0, steps, steps * step_s / 60.0,
          sim::to_string(row->status), graph * step_s / 60.0, 100.0 * graph / std::max(1.0, steps),
          graph_f > 0 ? 100.0 * graph / graph_f : 100.0, graph_f * step_s / 60.0, star * step_s / 60.0,
          100.0 * star / std::max(1.0, steps), star_f * step_s / 60.0);
      if (t.incomplete_steps > 0) {
        std::cout << fmt::format("  incomplete steps: {} of {} (marked in the trace: columns complete, missing)\n",
                                 t.incomplete_steps, t.steps);
      }
    }
    // Every relay's sample verdicts (relay_samples.csv; relay<k>_samples.csv with several).
    long rejected = 0;
    std::vector<std::string> sample_files;
    for (int k = 1; k <= m.scenario.relays; ++k) {
      const fs::path file = fs::path(out) / (sim::relay_namespace(k, m.scenario.relays) + "_samples.csv");
      sample_files.push_back(file.string());
      std::ifstream samples(file);
      if (!samples) {  // a relay that never finished writes none: say so, not 0
        problem(fmt::format("  {} is missing: that relay's rejected samples are not counted\n", file.string()));
        continue;
      }
      std::getline(samples, header);
      for (std::string l; std::getline(samples, l);) {
        if (l.find("rejected") != std::string::npos) rejected += std::stol(l.substr(l.rfind(',') + 1));
      }
    }
    std::cout << fmt::format("  telemetry samples rejected by the relay{}: {} (details: {})\n", m.scenario.relays > 1 ? "s" : "",
                             rejected, fmt::join(sample_files, ", "));
    if (!died.empty()) problem(fmt::format("  UAV processes that died during the mission: {}\n", fmt::join(died, ", ")));
    if (!no_plots && (result == cli::kExitOk || result == cli::kExitIncomplete)) {
      if (cli::run_plot(argv[0], "experiment_figures.py", {out, m.scenario_id, fmt::format("{}", m.scenario.step_s)})) {
        std::cout << "  trajectories: " << (fs::path(out) / "fig4_trajectories.png").string() << "\n";
      }
    }
    // A STOP keeps status 0, but the mission is not complete: it says where it stopped.
    const bool partial = row && row->status == sim::RunStatus::kPartial;
    const std::string what = result == cli::kExitOk && partial
                                 ? fmt::format("stopped at step {} (partial)", row->totals.steps - 1)
                                 : std::string(mission::describe_exit(result));
    const std::string status_line =
        fmt::format("mission status {}: {}{}\n", result, what,
                    row ? fmt::format(" ({} steps recorded, {} incomplete{})", row->totals.steps, row->totals.incomplete_steps,
                                      m.scenario.relays > 1
                                          ? fmt::format(", {} relay steps planned without a peer's plan", row->totals.plans_missed)
                                          : std::string())
                        : std::string(" (no summary written)"));
    if (result == cli::kExitOk) {
      std::cout << status_line;
    } else {
      problem(status_line);
    }
    return result;
  });
}
