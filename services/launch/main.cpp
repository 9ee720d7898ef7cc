// uavrelay-launch: starts one process per UAV plus the clock and the recorder,
// prefixes every child's log lines with its name, forwards Ctrl-C, stops everyone
// when a child fails, and prints the connectivity summary at the end.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/tools/cli.hpp"
#include "uavrelay/tools/plot.hpp"

extern char** environ;

using namespace uavrelay;
namespace fs = std::filesystem;

namespace {

volatile sig_atomic_t g_interrupted = 0;
extern "C" void on_signal(int) { g_interrupted = 1; }

struct Child {
  Child(std::string n, std::vector<std::string> a) : name(std::move(n)), argv(std::move(a)) {}
  std::string name;
  std::vector<std::string> argv;
  pid_t pid = -1;
  int out_fd = -1;
  std::string buffer;  ///< partial line
  bool running = false;
  int status = 0;
};

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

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
  std::vector<char*> env;
  for (auto& e : env_store) env.push_back(e.data());
  env.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, args[0], &fa, &attr, args.data(), env.data());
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

bool failed(int status) { return !(WIFEXITED(status) && WEXITSTATUS(status) == 0); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Launch a mission: recorder, relay, one tracker per UAV and the clock, as separate processes.",
               "uavrelay-launch"};
  std::string mission_file = "configs/missions/paper.yaml";
  std::string out_dir;
  int domain = -1;
  double time_scale = 0.0;
  bool no_plots = false;
  std::vector<std::string> inject;
  app.add_option("mission", mission_file, "mission YAML")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output directory (default: the mission's out)");
  app.add_option("--domain", domain, "DDS domain id (overrides the mission)")->check(CLI::Range(0, 230));
  app.add_option("--time-scale", time_scale, "run in real time at this speed-up instead of lockstep")->check(tools::kPositive);
  app.add_flag("--no-plots", no_plots, "skip the trajectory PNG");
  app.add_option("--child-args", inject, "testing: NAME=ARGS appended to one child's command line")->group("");
  return tools::run_cli(app, argc, argv, [&] {
    const config::MissionConfig m = config::load_mission(mission_file);
    const std::string out = out_dir.empty() ? m.out_dir : out_dir;
    const int dom = domain >= 0 ? domain : m.domain_id;
    std::error_code ec;
    const fs::path self = fs::canonical("/proc/self/exe", ec);
    const fs::path bin = ec ? fs::path(argv[0]).parent_path() : self.parent_path();
    const auto common = [&](std::vector<std::string> a) {
      a.insert(a.end(), {"--config", mission_file, "--domain", std::to_string(dom)});
      return a;
    };
    std::vector<Child> children;
    children.emplace_back("recorder", common({(bin / "uavrelay-recorder").string(), "--out", out}));
    children.emplace_back("relay", common({(bin / "uavrelay-relay").string(), "--out", out}));
    // Tracker ids come from the scenario (build it once, here).
    auto trajs = config::build_trajectories(m.scenario);
    const auto traj = std::find_if(trajs.begin(), trajs.end(), [&](const auto& t) { return t.name == m.scenario_id; });
    for (auto id : traj->ids) {
      children.emplace_back("tracker" + std::to_string(id),
                            common({(bin / "uavrelay-tracker").string(), "--id", std::to_string(id)}));
    }
    std::vector<std::string> clock_args = common({(bin / "uavrelay-clock").string()});
    if (time_scale > 0.0) clock_args.insert(clock_args.end(), {"--time-scale", fmt::format("{}", time_scale)});
    children.emplace_back("clock", clock_args);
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
    std::cout << fmt::format("launching {} processes on DDS domain {} ({} trackers, {} F={} R={:g} km), outputs in {}\n",
                             children.size(), dom, traj->ids.size(), m.algorithm, m.horizon, m.range_m / 1000.0, out);
    for (auto& c : children) spawn(c);

    enum class Phase { kRunning, kStopping } phase = Phase::kRunning;
    int result = tools::kExitOk;
    double stop_deadline = 0.0;
    const auto stop_all = [&](int sig, double grace_s) {
      for (auto& c : children)
        if (c.running) kill(c.pid, sig);
      phase = Phase::kStopping;
      stop_deadline = now_s() + grace_s;
    };
    bool killed_hard = false;
    for (;;) {
      std::vector<pollfd> fds;
      for (auto& c : children)
        if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
      if (!fds.empty()) poll(fds.data(), fds.size(), 50);
      else std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (auto& c : children) pump(c, width, false);
      for (auto& c : children) {
        if (!c.running) continue;
        int status = 0;
        if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
          c.running = false;
          c.status = status;
          pump(c, width, true);
          if (phase == Phase::kRunning && failed(status)) {
            std::cout << fmt::format("{} failed ({}): stopping the mission\n", c.name, describe_status(status));
            result = tools::kExitFailure;
            stop_all(SIGTERM, 5.0);
          } else if (phase == Phase::kRunning && c.name == "clock") {
            phase = Phase::kStopping;  // the mission is over: the others finish on the last tick
            stop_deadline = now_s() + 15.0;
          }
        }
      }
      if (g_interrupted && phase == Phase::kRunning) {
        std::cout << "interrupted: stopping every process\n";
        result = 130;
        stop_all(SIGINT, 5.0);
      }
      const bool any = std::any_of(children.begin(), children.end(), [](const Child& c) { return c.running; });
      if (!any) break;
      if (phase == Phase::kStopping && now_s() > stop_deadline && !killed_hard) {
        for (auto& c : children) {
          if (!c.running) continue;
          std::cout << fmt::format("{} did not stop in time: killing it\n", c.name);
          kill(c.pid, SIGKILL);
        }
        killed_hard = true;
        if (result == tools::kExitOk) result = tools::kExitFailure;
      }
    }
    for (auto& c : children) pump(c, width, true);
    if (result == tools::kExitOk) {
      for (const auto& c : children) {
        if (failed(c.status)) {
          std::cout << fmt::format("{} ended with {}\n", c.name, describe_status(c.status));
          result = tools::kExitFailure;
        }
      }
    }
    // The connectivity summary, from the recorder's summary.csv.
    std::ifstream f(fs::path(out) / "summary.csv");
    std::string header, line;
    if (std::getline(f, header) && std::getline(f, line)) {
      std::vector<std::string> v;
      std::stringstream ls(line);
      for (std::string x; std::getline(ls, x, ',');) v.push_back(x);
      if (v.size() >= 9) {
        const double steps = std::stod(v[4]), star = std::stod(v[5]), graph = std::stod(v[6]), star_f = std::stod(v[7]),
                     graph_f = std::stod(v[8]);
        const double step_s = m.scenario.step_s;
        std::cout << fmt::format(
            "\nconnectivity summary: scenario {}, {} F={}, R = {:g} km, {:.0f} steps ({:.1f} min)\n"
            "  network connected (multi-hop): {:.1f} min = {:.1f} % of the run, {:.1f} % of the {:.1f} min it could be\n"
            "  star (single-hop):             {:.1f} min = {:.1f} % of the run, bound {:.1f} min\n",
            v[0], v[2], v[3], std::stod(v[1]) / 1000.0, steps, steps * step_s / 60.0, graph * step_s / 60.0,
            100.0 * graph / std::max(1.0, steps), graph_f > 0 ? 100.0 * graph / graph_f : 100.0, graph_f * step_s / 60.0,
            star * step_s / 60.0, 100.0 * star / std::max(1.0, steps), star_f * step_s / 60.0);
      }
    }
    std::ifstream samples(fs::path(out) / "relay_samples.csv");
    long rejected = 0;
    std::getline(samples, header);
    for (std::string l; std::getline(samples, l);) {
      if (l.find("rejected") != std::string::npos) rejected += std::stol(l.substr(l.rfind(',') + 1));
    }
    std::cout << fmt::format("  telemetry samples rejected by the relay: {} (details: {})\n", rejected,
                             (fs::path(out) / "relay_samples.csv").string());
    if (!no_plots && result == tools::kExitOk) {
      if (tools::run_plot(argv[0], "experiment_figures.py", {out, m.scenario_id, fmt::format("{}", m.scenario.step_s)})) {
        std::cout << "  trajectories: " << (fs::path(out) / "fig4_trajectories.png").string() << "\n";
      }
    }
    return result;
  });
}
