// The process: signals and stop requests, logging, clocks, the way out by lease.
#include "service.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "uavrelay/cli/cli.hpp"

namespace uavrelay::services {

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

void request_abort() {
  g_aborted = true;
  g_stop = true;
}

std::int64_t utc_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}


void leave_by_lease(int status) {
  spdlog::default_logger()->flush();
  std::fflush(nullptr);
  std::_Exit(status);  // no destructors, no atexit: the participant is never deleted, so never announced gone
}

void log_at(mission::LogLevel level, const std::string& line) {
  switch (level) {
    case mission::LogLevel::kInfo: spdlog::info("{}", line); break;
    case mission::LogLevel::kWarning: spdlog::warn("{}", line); break;
    case mission::LogLevel::kError: spdlog::error("{}", line); break;
  }
}

}  // namespace uavrelay::services
