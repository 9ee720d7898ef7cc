// uavrelay-ctl: a ground station's hand on a running mission. Sends START, STOP or
// ABORT on rt/[<ns>/]mission/command and shows every process's health from
// rt/[<ns>/]mission/health, over DDS, from any host of the mission's network
// (ctl_ops.hpp).
#include <CLI/CLI.hpp>

#include "ctl_ops.hpp"
#include "uavrelay/config/limits.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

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
    if (status->parsed()) return show_status(*p, m, wait_s, csv);
    namespace K = msg::MissionCommand_Constants;
    if (start->parsed()) return send_command(*p, m, K::START, "START", reason, timeout_s);
    if (stop->parsed()) return send_command(*p, m, K::STOP, "STOP", reason, timeout_s);
    return send_command(*p, m, K::ABORT, "ABORT", reason, timeout_s);
  });
}
