#include "uavrelay/mission/launch_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/mission/roles.hpp"
#include "uavrelay/sim/fleet.hpp"

namespace uavrelay::mission {

std::vector<LaunchChild> launch_plan(const LaunchSettings& s) {
  const auto common = [&](std::vector<std::string> a) {
    a.insert(a.end(), {"--config", s.mission_file, "--domain", std::to_string(s.domain)});
    if (s.time_scale > 0.0) a.insert(a.end(), {"--time-scale", fmt::format("{}", s.time_scale)});
    if (s.observers >= 0) a.insert(a.end(), {"--observers", std::to_string(s.observers)});
    for (const auto& e : s.discovery_servers) a.insert(a.end(), {"--discovery-server", e});
    for (const auto& e : s.peers) a.insert(a.end(), {"--peer", e});
    return a;
  };
  std::vector<LaunchChild> children;
  if (s.own_discovery_server) {
    children.push_back({"discovery",
                        {"fast-discovery-server", "-i", "0", "-l", s.own_discovery_server->first, "-p",
                         std::to_string(s.own_discovery_server->second)},
                        false, true});
  }
  // Names, executables and kinds from the role table.
  const auto binary = [&](Role r) { return s.bin_dir + "/" + std::string(role_spec(r).binary); };
  const auto add = [&](Role r, std::string name, const std::vector<std::string>& argv) {
    children.push_back({std::move(name), common(argv), role_spec(r).uav, false});
  };
  const auto name_of = [](Role r) { return std::string(role_spec(r).name); };
  std::vector<std::string> recorder{binary(Role::kRecorder), "--out", s.out_dir};
  if (s.record_mcap) recorder.insert(recorder.end(), {"--mcap", "mission.mcap", "--mcap-compression", s.mcap_compression});
  add(Role::kRecorder, name_of(Role::kRecorder), recorder);
  // One process per relay, each with its own restart policy (a UAV process).
  for (int k = 1; k <= s.relays; ++k) {
    std::vector<std::string> a{binary(Role::kRelay), "--out", s.out_dir};
    if (s.relays > 1) a.insert(a.end(), {"--relay-index", std::to_string(k)});
    add(Role::kRelay, sim::relay_namespace(k, s.relays), a);
  }
  // The simulated radio: infrastructure, as the recorder.
  if (s.radio) add(Role::kRadio, name_of(Role::kRadio), {binary(Role::kRadio)});
  for (auto id : s.tracker_ids) add(Role::kTracker, name_of(Role::kTracker) + std::to_string(id), {binary(Role::kTracker), "--id", std::to_string(id)});
  add(Role::kClock, name_of(Role::kClock), {binary(Role::kClock)});
  return children;
}

std::optional<std::string> inject_args(std::vector<LaunchChild>& children, const std::vector<std::string>& specs) {
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) return fmt::format("{}: expected NAME=ARGS", spec);
    const std::string name = spec.substr(0, eq);
    if (std::none_of(children.begin(), children.end(), [&](const auto& c) { return c.name == name; })) {
      return fmt::format("{}: the mission has no process {}", spec, name);
    }
    for (auto& c : children) {
      if (c.name != name) continue;
      std::istringstream words(spec.substr(eq + 1));
      for (std::string w; words >> w;) c.argv.push_back(w);
    }
  }
  return std::nullopt;
}

long rejected_samples(const std::string& verdicts_csv) {
  std::istringstream in(verdicts_csv);
  std::string line;
  std::getline(in, line);  // header
  long rejected = 0;
  while (std::getline(in, line)) {
    if (line.find("rejected") != std::string::npos) rejected += std::stol(line.substr(line.rfind(',') + 1));
  }
  return rejected;
}

std::vector<ReportLine> launch_report(const LaunchOutcome& o) {
  std::vector<ReportLine> out;
  const auto& row = o.summary;
  if (row) {
    const auto& t = row->totals;
    const double steps = static_cast<double>(t.steps), graph = static_cast<double>(t.graph_connected_steps),
                 star = static_cast<double>(t.star_connected_steps), graph_f = static_cast<double>(t.graph_feasible_steps),
                 star_f = static_cast<double>(t.star_feasible_steps);
    const double step_s = o.step_s;
    out.push_back({fmt::format("\nconnectivity summary: scenario {}, {} F={}, R = {:g} km, {:.0f} steps ({:.1f} min), recording {}\n"
                               "  network connected (multi-hop): {:.1f} min = {:.1f} % of the run, {:.1f} % of the {:.1f} min it could be\n"
                               "  star (single-hop):             {:.1f} min = {:.1f} % of the run, bound {:.1f} min\n",
                               row->scenario, row->algorithm, row->horizon, row->range_m / 1000.0, steps, steps * step_s / 60.0,
                               sim::to_string(row->status), graph * step_s / 60.0, 100.0 * graph / std::max(1.0, steps),
                               graph_f > 0 ? 100.0 * graph / graph_f : 100.0, graph_f * step_s / 60.0, star * step_s / 60.0,
                               100.0 * star / std::max(1.0, steps), star_f * step_s / 60.0),
                   false});
    if (t.incomplete_steps > 0) {
      out.push_back({fmt::format("  incomplete steps: {} of {} (marked in the trace: columns complete, missing)\n", t.incomplete_steps, t.steps),
                     false});
    }
  }
  long rejected = 0;
  std::vector<std::string> files;
  for (const auto& v : o.verdicts) {
    files.push_back(v.path);
    if (!v.rejected) {  // a relay that never finished writes none: say so, not 0
      out.push_back({fmt::format("  {} is missing: that relay's rejected samples are not counted\n", v.path), true});
      continue;
    }
    rejected += *v.rejected;
  }
  out.push_back({fmt::format("  telemetry samples rejected by the relay{}: {} (details: {})\n", o.relays > 1 ? "s" : "", rejected,
                             fmt::join(files, ", ")),
                 false});
  if (!o.died.empty()) out.push_back({fmt::format("  UAV processes that died during the mission: {}\n", fmt::join(o.died, ", ")), true});
  if (o.figure) out.push_back({"  trajectories: " + *o.figure + "\n", false});
  // A STOP keeps status 0, but the mission is not complete: it says where it stopped.
  const bool partial = row && row->status == sim::RunStatus::kPartial;
  const std::string what = o.status == code(ExitStatus::kComplete) && partial ? fmt::format("stopped at step {} (partial)", row->totals.steps - 1)
                                                                              : std::string(describe_exit(o.status));
  const std::string recorded =
      row ? fmt::format(" ({} steps recorded, {} incomplete{})", row->totals.steps, row->totals.incomplete_steps,
                        o.relays > 1 ? fmt::format(", {} relay steps planned without a peer's plan", row->totals.plans_missed) : std::string())
          : std::string(" (no summary written)");
  out.push_back({fmt::format("mission status {}: {}{}\n", o.status, what, recorded), o.status != code(ExitStatus::kComplete)});
  return out;
}

}  // namespace uavrelay::mission
