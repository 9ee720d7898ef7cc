#pragma once
// uavrelay-ctl's two jobs over its participant: listening to every process's health
// (status) and sending a command that every process hears (start, stop, abort).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <thread>

#include "../common/service.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mission/protocol.hpp"

namespace uavrelay::services {

inline const char* state_name(std::uint8_t s) {
  namespace H = msg::ProcessHealth_Constants;
  switch (s) {
    case H::STARTING: return "starting";
    case H::READY: return "ready";
    case H::RUNNING: return "running";
    case H::FINISHED: return "finished";
    case H::STOPPING: return "stopping";
    default: return "unknown";
  }
}

/// Every process of the mission, from the mission file: the step reporters and the clock.
inline std::vector<std::string> mission_processes(const Mission& m) {
  std::vector<std::string> expected = step_reporter_names(m);
  expected.emplace_back(mission::role_spec(Role::kClock).name);
  return expected;
}

/// Listens `wait_s` to the health topic and prints every process the mission file
/// names, answered or not: 0 all answered, 3 some did not (each listed missing, with the
/// likely cause), 1 none did.
inline int show_status(transport::Participant& participant, const Mission& m, double wait_s, bool csv) {
  auto* p = &participant;
  const std::vector<std::string> expected = mission_processes(m);
  auto reader = p->reader<msg::ProcessHealthPubSubType>(m.topics.health(), transport::kHealthQos, m.health_history());
  std::map<std::string, msg::ProcessHealth> last;
  const double until = wall_s() + wait_s;
  while (wall_s() < until && !stop_requested().load()) {
    std::vector<msg::ProcessHealth> got;
    reader.take(got);
    for (auto& h : got) last[h.participant()] = h;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Every process the mission file names, answered or not: for one that did not, why
  // (mission::unmatched_cause, from what discovery shows).
  std::vector<mission::DiscoveredParticipant> seen;
  for (const auto& peer : p->peers()) seen.push_back({peer.name, peer.user_data});
  std::vector<std::pair<std::string, std::string>> missing;  // name, likely cause
  for (const auto& e : expected) {
    if (last.count(e) == 0) missing.emplace_back(e, mission::unmatched_cause(e, m.topics.participant(""), m.protocol, seen));
  }
  if (csv) {
    fmt::print("participant,host,pid,state,step,uptime_s,samples_rejected,detail\n");
    for (const auto& [name, h] : last) {
      fmt::print("{},{},{},{},{},{:.1f},{},\"{}\"\n", name, h.host(), h.pid(), state_name(h.state()), h.step(),
                 h.uptime_s(), h.samples_rejected(), h.detail());
    }
    for (const auto& [name, why] : missing) fmt::print("{},,,missing,,,,\"{}\"\n", name, why);
  } else {
    fmt::print("{:<12} {:<16} {:>8} {:<9} {:>7} {:>9} {:>8}  {}\n", "participant", "host", "pid", "state", "step",
               "uptime_s", "rejected", "detail");
    for (const auto& [name, h] : last) {
      fmt::print("{:<12} {:<16} {:>8} {:<9} {:>7} {:>9.1f} {:>8}  {}\n", name, h.host(), h.pid(), state_name(h.state()),
                 h.step(), h.uptime_s(), h.samples_rejected(), h.detail());
    }
    for (const auto& [name, why] : missing) fmt::print("{:<12} {:<16} {:>8} {:<9} {:>7} {:>9} {:>8}  {}\n", name, "", "", "missing", "", "", "", why);
  }
  if (last.empty()) {
    spdlog::error("no process of this mission answered on DDS domain {} within {:g} s", m.config.domain_id, wait_s);
    return cli::kExitFailure;
  }
  if (!missing.empty()) {
    spdlog::warn("{} of the mission's {} processes did not answer within {:g} s", missing.size(), expected.size(), wait_s);
    return cli::kExitIncomplete;
  }
  return cli::kExitOk;
}

/// Sends `command` (msg::MissionCommand_Constants) once every process listens, or at
/// `timeout_s` to those that do: 0 every process heard it, 3 only some, 1 none.
inline int send_command(transport::Participant& participant, const Mission& m, std::uint8_t command, const char* what,
                        const std::string& reason, double timeout_s) {
  auto* p = &participant;
  const std::vector<std::string> expected = mission_processes(m);
  msg::MissionCommand c;
  c.command(command);
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  c.issuer(fmt::format("uavrelay-ctl@{} pid {}", host, getpid()));
  c.reason(reason);
  auto writer = p->writer<msg::MissionCommandPubSubType>(m.topics.command(), transport::kCommandQos);
  // Every process of the mission reads commands: wait until all of them matched, then
  // send; past the timeout, send to those that did and say that the rest did not hear
  // it (status 3). No "quiet for a while" guess: under load discovery can pause for
  // longer than any.
  const auto listeners = static_cast<int>(expected.size());
  const double until = wall_s() + timeout_s;
  int matched = writer.matched();
  while (matched < listeners && wall_s() < until && !stop_requested().load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    matched = writer.matched();
  }
  if (matched == 0) {
    spdlog::error("no process of this mission listens on DDS domain {} ({}): {} not sent", m.config.domain_id,
                  m.topics.command(), what);
    return cli::kExitFailure;
  }
  if (!writer.write(c)) {
    spdlog::error("{} refused by the middleware", what);
    return cli::kExitFailure;
  }
  const bool acked = writer.wait_acked(std::chrono::milliseconds(static_cast<long>(1000.0 * std::max(0.5, until - wall_s()))));
  spdlog::info("{} sent to {} process(es){}", what, matched, acked ? ", all acknowledged" : "; not all acknowledged in time");
  if (!acked) return cli::kExitFailure;
  if (matched < listeners) {
    spdlog::warn("only {} of the mission's {} processes listened within {:g} s: the others did not hear the {}", matched,
                 listeners, timeout_s, what);
    return cli::kExitIncomplete;
  }
  return cli::kExitOk;
}

}  // namespace uavrelay::services
