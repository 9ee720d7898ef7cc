// uavrelay-view: a mission's live view. Reads the mission's topics over DDS (as the
// recorder does, without taking part in the steps) and serves, on one port:
//  - the Foxglove WebSocket protocol (foxglove.websocket.v1): every topic as a CDR
//    channel with its ros2idl schema, plus what viewers draw (libs/viewing):
//    /viewer/scene (foxglove.SceneUpdate) and, with mission.origin, /<uav>/fix
//    (foxglove.LocationFix), both JSON. Foxglove connects to ws://HOST:PORT;
//  - a browser page at http://HOST:PORT/ (configs/viewer: a live map and a timeline of
//    connected / feasible steps; plain HTML and JavaScript, no build step, no internet).
// Bound to 127.0.0.1 unless told otherwise: it bypasses DDS access control (anyone who
// reaches the port sees the whole mission). It keeps serving the last messages after the
// mission ends, until stopped (Ctrl-C), or exits with --exit-after-mission. The step
// assembly is mission::ViewerNode's; view_ports.hpp is its DDS and WebSocket side.
// With --replay FILE it serves a recording instead, as if live (replay.hpp).
#include "replay.hpp"
#include "view_ports.hpp"

using namespace uavrelay;
using namespace uavrelay::services;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Live view of a mission: Foxglove WebSocket server and a browser map on one port.", "uavrelay-view"};
  MissionOptions mission;
  ViewOptions o;
  mission::ViewerSettings s;
  ReplayOptions replay;
  add_mission_options(app, mission, argv[0]);
  add_view_options(app, o, s);
  add_replay_options(app, replay);
  return cli::run_cli(app, argc, argv, [&] {
    setup_logging("view");
    install_signal_handlers();
    if (o.www.empty()) o.www = default_www(argv[0]);
    if (!fs::exists(o.www / "index.html")) throw cli::UsageError("no index.html in " + o.www.string() + " (--www)");
    if (!replay.file.empty()) return run_replay(replay, o, s.exit_after_mission);
    const Mission m = load_mission(mission, argv[0]);
    s.roster = m.trajectory.ids;
    s.relays = static_cast<std::size_t>(m.run.fleet.relays);  // each drawn; the estimates are the first live relay's
    s.range_m = m.config.range_m;
    s.step_s = m.trajectory.step_s;
    s.uncertainty_k_s = m.run.relay.uncertainty_k_s;
    DdsViewerPorts ports(m, o);
    mission::ViewerNode view(ports, s);
    spdlog::info("domain {}, {} trackers; showing the mission as it flies", m.config.domain_id, s.roster.size());
    const bool over = view.run();
    spdlog::info("stopping: {} scenes shown, the last step {}; {} clients served", view.scenes(), view.shown(), ports.clients());
    return over ? cli::kExitOk : signal_exit();
  });
}
