// uavrelay-ctl: a ground station's hand on a running mission. Sends START, STOP or
// ABORT on rt/[<ns>/]mission/command and shows every process's health from
// rt/[<ns>/]mission/health, over DDS, from any host of the mission's network.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <thread>

#include "../common/service.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/mission/protocol.hpp"
#include "uavrelay/cli/cli.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

namespace {
const char* state_name(std::uint8_t s) {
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
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Command a running mission and watch its processes over DDS (rt/[<ns>/]mission/command, .../health).",
               "uavrelay-ctl"};
  MissionOptions mission;
  add_mission_options(app, mission, argv[0]);
  std::string reason;
  double timeout_s = 5.0, wait_s = 2.0;
  bool csv = false;
  auto* start = app.add_subcommand("start", "begin a mission whose file says start: command");
  auto* stop = app.add_subcommand("stop", "end the mission after the current step (recording marked partial)");
  auto* abort = app.add_subcommand("abort", "stop every process now (status 4)");
  auto* status = app.add_subcommand("status", "every process's state, step and health");
  for (auto* c : {start, stop, abort}) {
    c->add_option("--reason", reason, "logged by every process that acts on it");
    c->add_option("--timeout-s", timeout_s, "how long to wait for the mission's processes to hear it (at most an hour)")
        ->capture_default_str()->check(cli::in_range(0.001, config::limits::kMaxWaitS, "s"));
  }
  status->add_option("--wait-s", wait_s, "how long to listen (at most an hour)")->capture_default_str()->check(cli::in_range(0.001, config::limits::kMaxWaitS, "s"));
  status->add_flag("--csv", csv, "CSV instead of a table");
  app.require_subcommand(1);
  return cli::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission, argv[0]);
    setup_logging("ctl");
    install_signal_handlers();
    auto p = join_mission(m, fmt::format("ctl-{}", getpid()));
    // Every process of the mission, from the mission file: the step reporters and the clock.
    std::vector<std::string> expected = step_reporter_names(m);
    expected.emplace_back(mission::role_spec(Role::kClock).name);
    if (status->parsed()) {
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
    namespace K = msg::MissionCommand_Constants;
    msg::MissionCommand c;
    c.command(start->parsed() ? K::START : stop->parsed() ? K::STOP : K::ABORT);
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    c.issuer(fmt::format("uavrelay-ctl@{} pid {}", host, getpid()));
    c.reason(reason);
    auto writer = p->writer<msg::MissionCommandPubSubType>(m.topics.command(), transport::kCommandQos);
    const char* what = start->parsed() ? "START" : stop->parsed() ? "STOP" : "ABORT";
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
  });
}
