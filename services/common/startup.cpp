// The secure start: the endpoints a process needs matched before the mission starts, start probes, rejoining by re-executing itself.
#include "service.hpp"

#include <fcntl.h>
#include <linux/close_range.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace uavrelay::services {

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

}  // namespace uavrelay::services
