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
#include <limits>
#include <sstream>

#include "../common/mcap_recording.hpp"
#include "../common/follower.hpp"
#include "uavrelay/build_info/build_info.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/digest.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/core/format.hpp"
#include "uavrelay/mission/collected_row.hpp"
#include "uavrelay/mission/collector.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/provenance.hpp"
#include "uavrelay_msgs/msg/RadioDeliveryPubSubTypes.h"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/sim/trace_row.hpp"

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
    auto& loop = follower.loop;
    auto& reporter = follower.reporter;
    auto& ticks = follower.ticks;
    auto& startup = follower.startup;
    std::vector<transport::Reader<msg::SimTruthPubSubType>> truth;
    for (auto id : roster) {
      truth.push_back(p->reader<msg::SimTruthPubSubType>(m.topics.truth(id), transport::kTelemetryQos));
      loop.attach(truth.back());
    }
    auto relay_in = relay_readers(*p, m, loop);  // per relay, the collector's order
    std::vector<transport::Reader<msg::TrackerTelemetryPubSubType>> telemetry;  // only for the recording
    std::optional<transport::Reader<msg::RadioDeliveryPubSubType>> radio_decisions;  // only for the recording
    if (mcap) {
      for (auto id : roster) {
        telemetry.push_back(p->reader<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos));
        loop.attach(telemetry.back());
      }
      if (m.run.radio.kind != radio::RadioKind::kIdeal) {  // the simulated radio's decisions too
        radio_decisions.emplace(p->reader<msg::RadioDeliveryPubSubType>(m.topics.radio(), transport::kRadioQos));
        loop.attach(*radio_decisions);
      }
    }
    // Secure missions: every tracker's truth and the relay's outputs (besides the ticks
    // and reports) must match before the start, or this process rejoins.
    for (auto& t : truth) startup.need(t, 1);
    for (auto& r : relay_in) {
      startup.need(r.state, 1);
      startup.need(r.estimates, 1);
      startup.need(r.plans, 1);
    }
    follower.watch_start();

    // Lockstep: the relay may itself wait one lease for a dead tracker before it
    // publishes, so the recorder waits two. Real time: the relay's wait and a lease
    // (nobody waits for the recorder there, so a late relay state costs only recording
    // latency). mission/timings.hpp.
    mission::CollectorSettings cs;
    cs.roster = roster;
    cs.relays = relays;
    cs.wait_s = m.timings().recorder_waits_for_relay_s;
    cs.telemetry_must_arrive = m.lockstep();  // the README's rule, by mode
    mission::StepCollector collector(cs);
    sim::RunResult run;  // rows kept for the summary
    sim::RowAssembler assembler(relays.size(), m.config.range_m, false);
    std::vector<std::int64_t> last_plan_step(relays.size(), -1);  // plans are not part of a row: the recording waits for the last ones
    bool mcap_incomplete = false;      // ... and a recording without it is not a clean finish
    long incomplete_logged = 0;
    spdlog::info("domain {}, writing {}", m.config.domain_id, trace_path.string());

    // The recordings are dated by the mission's start, which the clock's ticks carry.
    const auto date_recordings = [&] {
      if (!mcap || mcap->dated() || !ticks.first_tick()) return;
      const auto start = static_cast<std::uint64_t>(std::max<std::int64_t>(ticks.first_tick()->start_utc_ns, 1));
      mcap->start_at(start);
      viewer->start_at(start);
      spdlog::info("recordings dated from the mission's start, {}", mcap::format_utc(start));
    };
    const auto write_step = [&](const mission::CollectedStep& c) {
      date_recordings();
      // The row from what each relay sent (sim/trace_row.hpp, as the in-process run), with
      // the mission's truth where a tracker's truth topic was silent (marked missing).
      sim::TraceRow r = mission::collected_row(c, assembler, m.trajectory, m.run.relay.uncertainty_k_s);
      if (!c.complete() && (++incomplete_logged <= 5 || incomplete_logged % 100 == 0)) {
        spdlog::warn("step {}: recorded incomplete (missing {}; holding the last relay state, the mission's truth)", c.step,
                     fmt::join(c.missing, ", "));
      }
      std::ostringstream line;
      sim::write_trace_row(line, r);
      trace.write_line(line.str());
      if (viewer) viewer->step(viewing::step_view(r, roster, m.config.range_m));
      run.rows.push_back(std::move(r));
      if (mcap) {
        mcap->step_done(c.step);
        viewer->step_done(c.step);
      }
      reporter.done(c.step);
    };
    const auto drain = [&] {
      for (std::size_t i = 0; i < N; ++i) {
        std::vector<msg::SimTruth> got;
        truth[i].take(got);
        for (const auto& g : got) {
          collector.offer(mission::TruthIn{g.uav_id(), g.step(), {g.position_m()[0], g.position_m()[1]}});
          if (mcap) mcap->record<msg::SimTruthPubSubType>(m.topics.truth(roster[i]), g, g.t_s());
        }
      }
      for (std::size_t i = 0; i < telemetry.size(); ++i) {
        std::vector<msg::TrackerTelemetry> got;
        telemetry[i].take(got);
        for (const auto& g : got) mcap->record<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(roster[i]), g, g.t_s());
      }
      if (radio_decisions) {
        std::vector<msg::RadioDelivery> got;
        radio_decisions->take(got);
        for (const auto& g : got) mcap->record<msg::RadioDeliveryPubSubType>(m.topics.radio(), g, g.t_s());
      }
      for (std::size_t k = 0; k < relays.size(); ++k) {
        const std::string& name = relays[k];
        std::vector<msg::RelayState> st;
        relay_in[k].state.take(st);
        for (const auto& x : st) {
          if (mcap) mcap->record<msg::RelayStatePubSubType>(m.topics.relay_state(name), x, x.t_s());
          collector.offer(mission::RelayStateIn{name, x.step(), {{x.position_m()[0], x.position_m()[1]}, x.heading_rad(), x.speed_mps()},
                                                x.estimate_count(), {x.missed_uav_ids().begin(), x.missed_uav_ids().end()},
                                                {x.missed_plans().begin(), x.missed_plans().end()}});
        }
        std::vector<msg::TrackerEstimate> es;
        relay_in[k].estimates.take(es);
        for (const auto& e : es) {
          if (mcap) mcap->record<msg::TrackerEstimatePubSubType>(m.topics.relay_estimates(name), e, e.t_s());
          collector.offer(mission::EstimateIn{name, e.step(), e.uav_id(), {e.position_m()[0], e.position_m()[1]}, e.heard(),
                                              e.sample_age_s(), {e.velocity_mps()[0], e.velocity_mps()[1]}});
        }
        std::vector<msg::RelayPlan> pl;
        relay_in[k].plans.take(pl);
        for (const auto& x : pl) {
          last_plan_step[k] = std::max(last_plan_step[k], x.step());
          run.plan_ms.push_back(x.compute_ms());  // every relay's planning time
          if (mcap) mcap->record<msg::RelayPlanPubSubType>(m.topics.relay_plan(name), x, x.t_s());
        }
      }
      for (const auto& ev : collector.take_events()) {
        if (ev.kind == mission::CollectorEvent::Kind::kLost) {
          spdlog::warn("{} silent for {:.3f} s at step {}: not waiting for it until it publishes again", ev.source, cs.wait_s, ev.step);
        } else {
          spdlog::info("{} is back (step {})", ev.source, ev.step);
        }
      }
    };
    const auto collect = [&]() -> std::size_t {
      drain();
      ticks.drain();
      date_recordings();
      collector.on_tick(ticks.follower().newest_step(), wall_s());
      while (auto c = collector.poll(wall_s())) write_step(*c);
      return collector.awaiting();
    };

    std::int64_t last_step = -1;
    while (const auto tick = ticks.next(collect)) {
      collector.on_tick(tick->step, wall_s());
      if (tick->last) last_step = tick->step;
    }
    int status = ticks.end_status(false);
    // The last tick: collect every step up to it (each waits at most its wait).
    while (status == cli::kExitOk && collector.next_step() <= last_step) {
      const std::size_t awaited = collect();
      if (stop_requested().load()) status = signal_exit();
      loop.wait(std::chrono::milliseconds(20), awaited);
    }
    // The relay publishes a step's plan after its state: give the last one a lease to
    // arrive, so the recording has it too.
    if (status == cli::kExitOk && mcap && !run.rows.empty()) {
      const std::int64_t want = run.rows.back().step;
      const auto oldest = [&] { return *std::min_element(last_plan_step.begin(), last_plan_step.end()); };
      for (const double until = wall_s() + m.timings().recorder_waits_for_last_plan_s; oldest() < want && wall_s() < until;) {
        loop.wait(std::chrono::milliseconds(20), 1);
        drain();
      }
      if (oldest() < want) {  // the recording lacks data: not a clean finish
        spdlog::warn("a relay's plan of step {} did not arrive: the recording ends at step {}'s (status 3)", want, oldest());
        mcap_incomplete = true;
      }
    }
    // Aborted or stopped: the steps the clock announced are still rows, marked.
    if (status != cli::kExitOk) {
      drain();
      for (const auto& c : collector.drain_due()) write_step(c);
    }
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
                 t.steps, steps, t.incomplete_steps, collector.late(), minutes(t.graph_connected_steps),
                 t.steps > 0 ? 100.0 * static_cast<double>(t.graph_connected_steps) / static_cast<double>(t.steps) : 0.0,
                 minutes(t.graph_feasible_steps), minutes(t.star_connected_steps));
    if (K > 1 && t.plans_missed > 0) {
      spdlog::warn("a relay planned without another relay's plan at {} (step, relay) pairs ({}; summary.csv plans_missed)", t.plans_missed,
                   m.lockstep() ? "lockstep: those steps are incomplete" : "real time: events");
    }
    status = mission::recording_status(status, t.incomplete_steps, mcap_incomplete);
    if (partial && status == cli::kExitOk) {
      // Stopped early (a STOP command): nothing flown was lost, but the mission is not whole.
      spdlog::warn("status 0: stopped early, {} of {} steps recorded (summary status partial)", t.steps, steps);
    } else {
      spdlog::info("status {}: {}", status, mission::describe_exit(status));
    }
    return follower.finish(status, "samples");  // (trace, summary, MCAP closed above)
  });
}
