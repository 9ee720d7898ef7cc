// uavrelay-recorder: writes the mission's trace and summary in the format of
// uavrelay-experiment (traces/<scenario>_<range_km>_<algorithm>_F<h>.csv and
// summary.csv, docs/formats.md), from the truth, relay state and estimate topics.
// Every step is a row, in order, written as soon as it is collected (the mission
// protocol's step collector, libs/mission): incomplete rows are marked, not dropped.
// With --mcap it also records every sample it reads, the trackers' telemetry and the
// simulated radio's decisions, into an MCAP file that rosbag2 and Foxglove open
// (services/common/mcap_recording.hpp).
// The loop is mission::RecorderNode's; recorder_ports.hpp is its Fast DDS side and
// recording_files.hpp its files.
#include "recording_files.hpp"

using namespace uavrelay;
using namespace uavrelay::services;

int main(int argc, char** argv) {
  CLI::App app{"Records a mission: summary.csv and a trace CSV, as uavrelay-experiment writes them.", "uavrelay-recorder"};
  MissionOptions mission;
  RecorderOptions o;
  add_mission_options(app, mission, argv[0]);
  add_recorder_options(app, o);
  return cli::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission, argv[0]);
    if (!o.out_dir.empty()) m.config.out_dir = o.out_dir;
    setup_logging("recorder");
    install_signal_handlers();
    RecordingFiles files(m, o.mcap_path, *mcap::parse_compression(o.mcap_compression));
    auto p = join_mission(m, "recorder");
    Follower follower(*p, m, "recorder", Role::kRecorder);
    DdsRecorderPorts ports(*p, m, follower, files.trace, files.mcap(), files.viewer());
    mission::RecorderNode node(ports, recorder_settings(m, files.mcap() != nullptr));
    spdlog::info("domain {}, writing {}", m.config.domain_id, files.path().string());
    const int end = follower.follow(false, false, [&] { return node.collect(); }, [&](const mission::Tick& tick) -> std::optional<int> {
      node.on_tick(tick);  // (rows report the steps: RecorderPorts::write_row)
      return std::nullopt;
    });
    const int status = files.finish(node, node.finish(end));
    return follower.finish(status, "samples");  // (trace, summary, MCAP closed above)
  });
}
