// uavrelay-launch: starts one process per UAV plus the clock and the recorder,
// prefixes every child's log lines with its name and forwards Ctrl-C. A UAV process
// (tracker, relay) that dies is logged and, with the restart policy, started again
// with back-off while the mission flies on; the infrastructure (clock, recorder, the
// simulated radio) dying aborts the mission (status 4). Its children stop when it
// dies. At the end it prints the connectivity summary and the mission's exit status.
// The plan and the report are mission::launch_plan's and launch_report's, the policy
// mission::Supervisor's; children.hpp runs the processes.
#include "launch_options.hpp"

using namespace uavrelay;

int main(int argc, char** argv) {
  CLI::App app{"Launch a mission: recorder, relay, one tracker per UAV and the clock, as separate processes.", "uavrelay-launch"};
  launch::LaunchOptions o;
  launch::add_launch_options(app, o, argv[0]);
  return cli::run_cli(app, argc, argv, [&] {
    const launch::Launch l = launch::prepare(o, argv[0]);
    const config::MissionConfig& m = l.config;
    const auto restart_plan = mission::launch_plan(l.settings);
    auto plan = restart_plan;
    if (auto why = mission::inject_args(plan, o.inject)) throw CLI::ValidationError("--child-args", *why);
    const bool batch = launch::schedule(o.scheduling, m.time);
    std::cout << fmt::format("launching {} processes on DDS domain {} ({} trackers, {}{} F={} R={:g} km, scheduling {}), outputs in {}\n",
                             plan.size(), l.settings.domain, l.settings.tracker_ids.size(),
                             m.scenario.relays > 1 ? fmt::format("{} relays, ", m.scenario.relays) : std::string(),
                             sim::to_string(m.algorithm), m.horizon, m.range_m / 1000.0, batch ? "batch" : "normal", l.settings.out_dir);
    launch::Children children(plan, restart_plan, l.restarts, m.restart_limit);
    const int result = children.run();
    for (const auto& line : mission::launch_report(launch::outcome(l, result, children.died(), !o.no_plots, argv[0]))) {
      if (line.problem) {
        launch::problem(line.text);
      } else {
        std::cout << line.text << std::flush;
      }
    }
    return result;
  });
}
