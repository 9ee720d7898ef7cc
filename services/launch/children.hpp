#pragma once
// The launcher's processes: starting a child (its own process group, its output piped
// and each line prefixed with its name, the launch's identity in its environment),
// reading what it writes, and running the plan under mission::Supervisor (restarts,
// back-off, stop and abort: the policy is the supervisor's, this carries out its actions).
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

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/mission/launch_plan.hpp"
#include "uavrelay/mission/supervisor.hpp"

extern char** environ;

namespace uavrelay::launch {

namespace fs = std::filesystem;

inline volatile sig_atomic_t g_interrupted = 0;
extern "C" inline void on_signal(int) { g_interrupted = 1; }

struct Child {
  explicit Child(mission::LaunchChild c) : name(std::move(c.name)), argv(std::move(c.argv)), uav(c.uav), server(c.server) {}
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
inline const std::string& run_id() {
  static const std::string id = [] {
    std::random_device rd;
    return fmt::format("launch-{:08x}{:08x}-{}", rd(), rd(), getpid());
  }();
  return id;
}

inline double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// How the children are scheduled (--scheduling). A lockstep mission is a throughput job:
// its processes hand each step's samples to one another, and under SCHED_OTHER every
// hand-off lets the woken reader preempt the writer (wake-up preemption), which on a
// few cores more than doubles the context switches. SCHED_BATCH tasks never preempt on
// wake-up: the writer runs on to its next wait (docs/performance.md). Real time keeps
// the launcher's own policy: there a sample's latency matters, not the wall time.
// Children inherit the launcher's policy (glibc's posix_spawn does not apply
// POSIX_SPAWN_SETSCHEDULER here), so the launcher sets its own; it only polls pipes.
enum class Scheduling { kAuto, kBatch, kNormal };

inline void spawn(Child& c) {
  int fds[2];
  // Close-on-exec: a later child must not inherit the read ends of its elders' pipes
  // (each tracker held one more descriptor than the one before it; the soak saw it).
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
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
inline void problem(const std::string& line) {
  std::cout.flush();
  std::cerr << line << std::flush;
}

inline void pump(Child& c, std::size_t width, bool flush_partial) {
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

inline std::string describe_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exit {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {}", WTERMSIG(status));
  return "stopped";
}

inline int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return mission::kSignalBase + WTERMSIG(status);
  return cli::kExitFailure;
}

// Above this many trackers the launch discovers through a discovery server of its own.
inline constexpr std::size_t kServerAboveTrackers = 32;

inline bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    if (!d.empty() && ::access((fs::path(d) / program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// A UDP port on 127.0.0.1 that nobody has bound now (the kernel's choice).
inline int free_udp_port() {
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

/// Runs the plan: every child started, then the supervisor's policy carried out until
/// it is done. Ctrl-C (SIGINT, SIGTERM) is forwarded as the supervisor says.
class Children {
 public:
  Children(const std::vector<mission::LaunchChild>& plan, const std::vector<mission::LaunchChild>& restart_plan, bool restarts, int restart_limit)
      : supervisor_(supervised(plan), {restarts, restart_limit}) {
    for (const auto& c : plan) children_.emplace_back(c);
    for (const auto& c : restart_plan) restart_argv_.push_back(c.argv);  // without the test-only injected arguments
    for (const auto& c : children_) width_ = std::max(width_, c.name.size());
  }
  /// Returns the mission's status (mission::Supervisor::result()).
  int run() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    for (auto& c : children_) spawn(c);
    for (std::size_t ci = 0; ci < children_.size(); ++ci) supervisor_.started(ci);
    while (!supervisor_.done()) {
      std::vector<pollfd> fds;
      for (auto& c : children_)
        if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
      if (!fds.empty()) poll(fds.data(), fds.size(), 50);
      else std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (auto& c : children_) pump(c, width_, false);
      for (std::size_t ci = 0; ci < children_.size(); ++ci) {
        Child& c = children_[ci];
        int status = 0;
        if (!c.running || waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
        c.running = false;
        c.status = status;
        pump(c, width_, true);
        carry_out(supervisor_.exited(ci, exit_code(status), describe_status(status), now_s()));
      }
      if (g_interrupted) carry_out(supervisor_.interrupted(now_s()));
      carry_out(supervisor_.tick(now_s()));
    }
    for (auto& c : children_) pump(c, width_, true);
    return supervisor_.result();
  }
  [[nodiscard]] const std::vector<std::string>& died() const { return supervisor_.died(); }

 private:
  static std::vector<mission::SupervisedChild> supervised(const std::vector<mission::LaunchChild>& plan) {
    std::vector<mission::SupervisedChild> s;
    for (const auto& c : plan) s.push_back({c.name, c.uav, c.server});
    return s;
  }
  void carry_out(const std::vector<mission::SupervisorAction>& actions) {
    using Kind = mission::SupervisorAction::Kind;
    for (const auto& a : actions) {
      Child& c = children_[a.child];
      switch (a.kind) {
        case Kind::kSay: problem(a.text); break;
        case Kind::kSpawn:
          c.argv = restart_argv_[a.child];
          spawn(c);
          supervisor_.started(a.child);
          break;
        case Kind::kSignalAll:
          for (auto& x : children_) {
            if (x.running) kill(x.pid, a.signal);
          }
          break;
        case Kind::kStopServers:
          for (auto& x : children_) {
            if (x.server && x.running) kill(x.pid, a.signal);
          }
          break;
        case Kind::kKill:
          if (c.running) kill(c.pid, a.signal);
          break;
      }
    }
  }

  std::vector<Child> children_;
  std::vector<std::vector<std::string>> restart_argv_;
  mission::Supervisor supervisor_;
  std::size_t width_ = 0;
};

}  // namespace uavrelay::launch
