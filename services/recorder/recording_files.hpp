#pragma once
// The recorder's files: the trace (durable, written row by row), provenance.csv, with
// --mcap the MCAP recordings (the topics and what viewers draw), and at the end
// summary.csv and the status; with the recorder's options and mission::RecorderNode's
// settings from the mission.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "recorder_ports.hpp"
#include "uavrelay/build_info/build_info.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/cli/digest.hpp"
#include "uavrelay/cli/paths.hpp"
#include "uavrelay/core/format.hpp"
#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/provenance.hpp"
#include "uavrelay/sim/report.hpp"

namespace uavrelay::services {

struct RecorderOptions {
  std::string out_dir;    ///< overrides the mission's out
  std::string mcap_path;  ///< empty: no MCAP recording
  std::string mcap_compression = "zstd";
};

inline void add_recorder_options(CLI::App& app, RecorderOptions& o) {
  app.add_option("--out", o.out_dir, "output directory (default: the mission's out)")->check(cli::kNonEmpty);
  app.add_option("--mcap", o.mcap_path,
                 "also record the mission's topics (telemetry, truth, relay state, estimates, plans) into this MCAP "
                 "file (ROS 2 profile, CDR, ros2idl schemas; relative to the output directory)")
      ->check(cli::kNonEmpty);
  app.add_option("--mcap-compression", o.mcap_compression,
                 "chunk compression of both recordings (zstd and lz4 are what Foxglove and rosbag2 read; none: plain chunks)")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}))
      ->capture_default_str();
}

/// The collector's waits: lockstep, the relay may itself wait one lease for a dead
/// tracker before it publishes, so the recorder waits two. Real time: the relay's wait
/// and a lease (nobody waits for the recorder there, so a late relay state costs only
/// recording latency). mission/timings.hpp.
inline mission::RecorderSettings recorder_settings(const Mission& m, bool plans_recorded) {
  mission::RecorderSettings rs;
  rs.collector.roster = m.trajectory.ids;
  rs.collector.relays = sim::relay_names(m.run.fleet.relays);
  rs.collector.wait_s = m.timings().recorder_waits_for_relay_s;
  rs.collector.telemetry_must_arrive = m.lockstep();  // the README's rule, by mode
  rs.late_columns = !m.lockstep();                     // real time: what came after its step, per step and tracker
  rs.truth = &m.trajectory;
  rs.uncertainty_k_s = m.run.relay.uncertainty_k_s;
  rs.range_m = m.config.range_m;
  rs.plans_recorded = plans_recorded;  // plans are not part of a row: a recording waits for the last ones
  rs.last_plan_wait_s = m.timings().recorder_waits_for_last_plan_s;
  return rs;
}

class RecordingFiles {
 public:
  /// Every file opened before any DDS: an unwritable out is found first.
  RecordingFiles(const Mission& m, const std::string& mcap_path, mcap::Compression compression = mcap::Compression::kZstd)
      : m_(m),
        row_{m.config.scenario_id, m.config.range_m, std::string(sim::to_string(m.config.algorithm)), m.config.horizon, {}, {}},
        trace_path_(trace_path(m, row_)), trace((std::filesystem::create_directories(trace_path_.parent_path()), trace_path_.string())),
        compression_(compression) {
    write_provenance();
    trace.write_line(sim::trace_header(m.trajectory.ids.size(), static_cast<std::size_t>(m.run.fleet.relays), !m.lockstep()));
    if (mcap_path.empty()) return;
    std::filesystem::path mp(mcap_path);
    if (mp.is_relative()) mp = std::filesystem::path(m.config.out_dir) / mp;
    const viewing::MissionInfo info = mission_info(m);
    mcap_ = std::make_unique<McapRecording>(mp.string(), compression, info);
    std::filesystem::path vp = mp;
    vp.replace_extension(".viewer.mcap");
    std::optional<autopilot::LocalProjection> globe;
    if (m.config.origin) globe.emplace(*m.config.origin);
    viewer_ = std::make_unique<ViewerRecording>(vp.string(), globe, m.config.scenario.sensors.altitude_m, compression, info);
    if (!globe) spdlog::info("no mission.origin: the viewer recording has no location fixes (Map panel)");
  }
  [[nodiscard]] const std::filesystem::path& path() const { return trace_path_; }
  [[nodiscard]] McapRecording* mcap() { return mcap_.get(); }
  [[nodiscard]] ViewerRecording* viewer() { return viewer_.get(); }

  /// The recording's end: the trace and the MCAP files closed, summary.csv written, the
  /// last lines said. Returns the recorder's status (node.status(status), after `status`
  /// so far).
  int finish(const mission::RecorderNode& node, int status) {
    trace.close();
    if (mcap_) {
      if (!mcap_->dated()) mcap_->start_at(static_cast<std::uint64_t>(utc_now_ns()));  // no tick ever came: dated now
      mcap_->close();
      viewer_->close();
      spdlog::info("{} messages recorded in {}, the viewer's in {}", mcap_->messages(), mcap_->path(), viewer_->path());
      for (const RecordingBytes& f : {mcap_->sizes(), viewer_->sizes()}) {
        spdlog::info("{}: {:.1f} kB, chunks {} ({:.1f} kB before compression)", f.path, f.bytes / 1e3, compression_name(compression_),
                     f.uncompressed_chunk_bytes / 1e3);
      }
    }
    const std::int64_t steps = static_cast<std::int64_t>(m_.trajectory.steps());
    row_.totals = node.summary();
    const bool partial = row_.totals.steps < steps;
    row_.status = partial ? sim::RunStatus::kPartial
                          : (row_.totals.incomplete_steps > 0 ? sim::RunStatus::kIncomplete : sim::RunStatus::kComplete);
    {
      DurableFile f((std::filesystem::path(m_.config.out_dir) / "summary.csv").string());
      f.write_line(sim::kSummaryHeader);
      f.write_line(sim::summary_line(row_));
      f.close();
    }
    const auto& t = row_.totals;
    const auto minutes = [&](long n) { return static_cast<double>(n) * m_.trajectory.step_s / 60.0; };
    spdlog::info("{} of {} steps recorded ({} incomplete, {} late samples dropped): connected {:.1f} min ({:.1f} %), feasible {:.1f} min, star {:.1f} min",
                 t.steps, steps, t.incomplete_steps, node.late(), minutes(t.graph_connected_steps),
                 t.steps > 0 ? 100.0 * static_cast<double>(t.graph_connected_steps) / static_cast<double>(t.steps) : 0.0,
                 minutes(t.graph_feasible_steps), minutes(t.star_connected_steps));
    if (m_.run.fleet.relays > 1 && t.plans_missed > 0) {
      spdlog::warn("a relay planned without another relay's plan at {} (step, relay) pairs ({}; summary.csv plans_missed)", t.plans_missed,
                   m_.lockstep() ? "lockstep: those steps are incomplete" : "real time: events");
    }
    status = node.status(status);
    if (partial && status == cli::kExitOk) {
      // Stopped early (a STOP command): nothing flown was lost, but the mission is not whole.
      spdlog::warn("status 0: stopped early, {} of {} steps recorded (summary status partial)", t.steps, steps);
    } else {
      spdlog::info("status {}: {}", status, mission::describe_exit(status));
    }
    return status;
  }

 private:
  // Named as the experiment names it (sim::trace_tag: "_disk", "_K2", "_disk_K2").
  static std::filesystem::path trace_path(const Mission& m, const sim::SummaryRow& row) {
    const std::string tag = sim::trace_tag(radio::to_string(m.run.radio.kind), m.run.fleet.relays, m.run.fleet.coordination);
    return std::filesystem::path(m.config.out_dir) / "traces" / sim::trace_name(row, tag);
  }
  // Where this recording came from, as an experiment records it (docs/formats.md): the
  // hash covers the mission file, its scenario file and flight log, and the run.
  void write_provenance() const {
    const auto& m = m_;
    const int K = m.run.fleet.relays;
    sim::Provenance prov;
    prov.program = "uavrelay-recorder";
    prov.version = std::string(build_info::version());
    prov.commit = std::string(build_info::commit());
    std::string h = "uavrelay-recorder provenance 1\n" + cli::config_files_text("mission", m.config.file, m.config.scenario);
    h += fmt::format("{} {} {} {} seed {} steps {} radio {}\n", m.config.scenario_id, format_number(m.config.range_m), row_.algorithm,
                     m.config.horizon, m.config.seed, m.trajectory.steps(), radio::to_string(m.run.radio.kind));
    if (K > 1) h += fmt::format("relays {} coordination {}\n", K, sim::to_string(m.run.fleet.coordination));
    prov.config_sha256 = cli::sha256_hex(h);
    prov.seed = std::to_string(m.config.seed);
    prov.preset = "online";  // missions fly the online information model
    prov.radio = std::string(radio::to_string(m.run.radio.kind));
    prov.step_s = format_number(m.trajectory.step_s);
    prov.runs = 1;
    if (K > 1) prov.relays = fmt::format("{} {}", K, sim::to_string(m.run.fleet.coordination));
    cli::write_file_atomically(std::filesystem::path(m.config.out_dir) / "provenance.csv",
                               [&](std::ostream& out) { sim::write_provenance(out, prov); });
  }

  const Mission& m_;
  sim::SummaryRow row_;
  std::filesystem::path trace_path_;

 public:
  DurableFile trace;

 private:
  std::unique_ptr<McapRecording> mcap_;
  std::unique_ptr<ViewerRecording> viewer_;
  mcap::Compression compression_;
};

}  // namespace uavrelay::services
