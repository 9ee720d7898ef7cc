// uavrelay-recorder: writes the mission's trace and summary in the format of
// uavrelay-experiment (traces/<scenario>_<range_km>_<algorithm>_F<h>.csv and
// summary.csv, docs/formats.md), from the truth, relay state and estimate topics.
// Every step is a row, in order, written as soon as it is collected (the mission
// protocol's step collector, libs/mission): incomplete rows are marked, not dropped.
// With --mcap it also records every sample it reads, the trackers' telemetry and the
// simulated radio's decisions, into an MCAP file that rosbag2 and Foxglove open
// (services/common/mcap_recording.hpp).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "recorder_ports.hpp"
#include "uavrelay/build_info/build_info.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/digest.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/core/format.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/provenance.hpp"
#include "uavrelay/sim/report.hpp"

using namespace uavrelay;
using namespace uavrelay::services;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Records a mission: summary.csv and a trace CSV, as uavrelay-experiment writes them.", "uavrelay-recorder"};
  MissionOptions mission;
  std::string out_dir;
  std::string mcap_path;
  add_mission_options(app, mission, argv[0]);
  app.add_option("--out", out_dir, "output directory (default: the mission's out)")->check(cli::kNonEmpty);
  app.add_option("--mcap", mcap_path,
                 "also record the mission's topics (telemetry, truth, relay state, estimates, plans) into this MCAP "
                 "file (ROS 2 profile, CDR, ros2idl schemas; relative to the output directory)")
      ->check(cli::kNonEmpty);
  return cli::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission, argv[0]);
    if (!out_dir.empty()) m.config.out_dir = out_dir;
    setup_logging("recorder");
    install_signal_handlers();
    const auto& roster = m.trajectory.ids;
    const std::size_t N = roster.size();
    // Several relays (relay.count K > 1): relay1..relayK, the trace's relay<k> columns.
    const int K = m.run.fleet.relays;
    const std::vector<std::string> relays = sim::relay_names(K);
    sim::SummaryRow row{m.config.scenario_id, m.config.range_m, std::string(sim::to_string(m.config.algorithm)), m.config.horizon, {}, {}};
    fs::create_directories(fs::path(m.config.out_dir) / "traces");
    // Named as the experiment names it (several relays: "_K2"; they fly the ideal radio).
    const std::string trace_tag = K > 1 ? fmt::format("K{}", K) : std::string(radio::to_string(m.run.radio.kind));
    const fs::path trace_path = fs::path(m.config.out_dir) / "traces" / sim::trace_name(row, trace_tag);
    DurableFile trace(trace_path.string());  // before any DDS: an unwritable out is found first
    // Where this recording came from, as an experiment records it (docs/formats.md): the
    // hash covers the mission file, its scenario file and flight log, and the run.
    {
      sim::Provenance prov;
      prov.program = "uavrelay-recorder";
      prov.version = std::string(build_info::version());
      prov.commit = std::string(build_info::commit());
      std::string h = "uavrelay-recorder provenance 1\n" + cli::config_files_text("mission", m.config.file, m.config.scenario);
      h += fmt::format("{} {} {} {} seed {} steps {} radio {}\n", m.config.scenario_id, format_number(m.config.range_m), row.algorithm,
                       m.config.horizon, m.config.seed, m.trajectory.steps(), radio::to_string(m.run.radio.kind));
      if (K > 1) h += fmt::format("relays {} coordination {}\n", K, sim::to_string(m.run.fleet.coordination));
      prov.config_sha256 = cli::sha256_hex(h);
      prov.seed = std::to_string(m.config.seed);
      prov.preset = "online";  // missions fly the online information model
      prov.radio = std::string(radio::to_string(m.run.radio.kind));
      prov.step_s = format_number(m.trajectory.step_s);
      prov.runs = 1;
      if (K > 1) prov.relays = fmt::format("{} {}", K, sim::to_string(m.run.fleet.coordination));
      cli::write_file_atomically(fs::path(m.config.out_dir) / "provenance.csv",
                                 [&](std::ostream& out) { sim::write_provenance(out, prov); });
    }
    trace.write_line(sim::trace_header(N, relays.size()));
    std::unique_ptr<McapRecording> mcap;
    std::unique_ptr<ViewerRecording> viewer;  // with --mcap: what viewers draw, beside it
    if (!mcap_path.empty()) {
      fs::path mp(mcap_path);
      if (mp.is_relative()) mp = fs::path(m.config.out_dir) / mp;
      mcap = std::make_unique<McapRecording>(mp.string());  // before any DDS too
      fs::path vp = mp;
      vp.replace_extension(".viewer.mcap");
      std::optional<autopilot::LocalProjection> globe;
      if (m.config.origin) globe.emplace(*m.config.origin);
      viewer = std::make_unique<ViewerRecording>(vp.string(), globe, m.config.scenario.sensors.altitude_m);
      if (!globe) spdlog::info("no mission.origin: the viewer recording has no location fixes (Map panel)");
    }

    auto p = join_mission(m, "recorder");
    Follower follower(*p, m, "recorder", Role::kRecorder);
    DdsRecorderPorts ports(*p, m, follower, trace, mcap.get(), viewer.get());
    // Lockstep: the relay may itself wait one lease for a dead tracker before it
    // publishes, so the recorder waits two. Real time: the relay's wait and a lease
    // (nobody waits for the recorder there, so a late relay state costs only recording
    // latency). mission/timings.hpp.
    mission::RecorderSettings rs;
    rs.collector.roster = roster;
    rs.collector.relays = relays;
    rs.collector.wait_s = m.timings().recorder_waits_for_relay_s;
    rs.collector.telemetry_must_arrive = m.lockstep();  // the README's rule, by mode
    rs.truth = &m.trajectory;
    rs.uncertainty_k_s = m.run.relay.uncertainty_k_s;
    rs.range_m = m.config.range_m;
    rs.plans_recorded = mcap != nullptr;  // plans are not part of a row: a recording waits for the last ones
    rs.last_plan_wait_s = m.timings().recorder_waits_for_last_plan_s;
    mission::RecorderNode node(ports, rs);
    spdlog::info("domain {}, writing {}", m.config.domain_id, trace_path.string());
    while (const auto tick = follower.ticks.next([&] { return node.collect(); })) node.on_tick(*tick);
    int status = node.finish(follower.ticks.end_status(false));
    const sim::RunResult& run = node.run();
    const std::int64_t steps = static_cast<std::int64_t>(m.trajectory.steps());
    trace.close();
    if (mcap) {
      if (!mcap->dated()) {  // no tick ever came: whatever was recorded is dated now
        mcap->start_at(static_cast<std::uint64_t>(utc_now_ns()));
      }
      mcap->close();
      viewer->close();
      spdlog::info("{} messages recorded in {}, the viewer's in {}", mcap->messages(), mcap->path(), viewer->path());
    }
    row.totals = sim::summarize(run);
    const bool partial = row.totals.steps < steps;
    row.status = partial ? sim::RunStatus::kPartial
                         : (row.totals.incomplete_steps > 0 ? sim::RunStatus::kIncomplete : sim::RunStatus::kComplete);
    {
      DurableFile f((fs::path(m.config.out_dir) / "summary.csv").string());
      f.write_line(sim::kSummaryHeader);
      f.write_line(sim::summary_line(row));
      f.close();
    }
    const auto& t = row.totals;
    const auto minutes = [&](long n) { return static_cast<double>(n) * m.trajectory.step_s / 60.0; };
    spdlog::info("{} of {} steps recorded ({} incomplete, {} late samples dropped): connected {:.1f} min ({:.1f} %), feasible {:.1f} min, star {:.1f} min",
                 t.steps, steps, t.incomplete_steps, node.late(), minutes(t.graph_connected_steps),
                 t.steps > 0 ? 100.0 * static_cast<double>(t.graph_connected_steps) / static_cast<double>(t.steps) : 0.0,
                 minutes(t.graph_feasible_steps), minutes(t.star_connected_steps));
    if (K > 1 && t.plans_missed > 0) {
      spdlog::warn("a relay planned without another relay's plan at {} (step, relay) pairs ({}; summary.csv plans_missed)", t.plans_missed,
                   m.lockstep() ? "lockstep: those steps are incomplete" : "real time: events");
    }
    status = node.status(status);
    if (partial && status == cli::kExitOk) {
      // Stopped early (a STOP command): nothing flown was lost, but the mission is not whole.
      spdlog::warn("status 0: stopped early, {} of {} steps recorded (summary status partial)", t.steps, steps);
    } else {
      spdlog::info("status {}: {}", status, mission::describe_exit(status));
    }
    return follower.finish(status, "samples");  // (trace, summary, MCAP closed above)
  });
}
