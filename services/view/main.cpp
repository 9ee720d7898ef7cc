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
// mission ends, until stopped (Ctrl-C), or exits with --exit-after-mission.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <thread>

#include "../common/cdr.hpp"
#include "../common/service.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/msgs/ros2idl_schemas.hpp"
#include "uavrelay/sim/trace_row.hpp"
#include "uavrelay/viewing/recording.hpp"
#include "uavrelay/viewing/scene.hpp"
#include "ws_server.hpp"

using namespace uavrelay;
using namespace uavrelay::services;
namespace fs = std::filesystem;

namespace {

// The www directory: the checkout's configs/viewer, or the installed share/uavrelay/viewer.
fs::path default_www(const char* argv0) {
  const fs::path bin = fs::weakly_canonical(fs::path(argv0)).parent_path();
  for (const fs::path& p : {bin / "../share/uavrelay/viewer", bin / "../../configs/viewer", fs::path(UAVRELAY_SOURCE_DIR) / "configs/viewer"}) {
    if (fs::exists(p / "index.html")) return fs::weakly_canonical(p);
  }
  return bin / "../share/uavrelay/viewer";
}

// One step's parts, until the scene can be drawn.
struct Partial {
  explicit Partial(std::size_t relays = 1) : state(relays), estimates(relays) {}
  std::vector<std::optional<msg::RelayState>> state;  ///< per relay
  std::vector<std::map<std::uint32_t, msg::TrackerEstimate>> estimates;  ///< per relay
  std::map<std::uint32_t, msg::SimTruth> truth;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Live view of a mission: Foxglove WebSocket server and a browser map on one port.", "uavrelay-view"};
  MissionOptions mission;
  std::string address = "127.0.0.1";
  int port = 8765;
  double max_rate_hz = 30.0;
  std::string www;
  bool exit_after = false;
  add_mission_options(app, mission, argv[0]);
  app.add_option("--address", address, "address to listen on (127.0.0.1: this host only; the view bypasses DDS access control)")
      ->capture_default_str();
  app.add_option("--port", port, "TCP port (0: any free one, printed)")->check(CLI::Range(0, 65535))->capture_default_str();
  app.add_option("--max-rate-hz", max_rate_hz, "messages per second per channel and client, at most (a slow client gets the newest)")
      ->check(cli::in_range(0.01, 1000.0, "Hz"))
      ->capture_default_str();
  app.add_option("--www", www, "directory of the browser page (default: the installed configs/viewer)");
  app.add_flag("--exit-after-mission", exit_after, "exit once the mission's last step is shown (default: serve until stopped)");
  return cli::run_cli(app, argc, argv, [&] {
    const Mission m = load_mission(mission, argv[0]);
    setup_logging("view");
    install_signal_handlers();
    const auto& roster = m.trajectory.ids;
    // Several relays: relay1..relayK, each drawn; the estimates shown are the first
    // live relay's (as the trace's).
    const int K = m.run.fleet.relays;
    const std::vector<std::string> relays = sim::relay_names(K);
    const fs::path www_dir = www.empty() ? default_www(argv[0]) : fs::path(www);
    if (!fs::exists(www_dir / "index.html")) throw cli::UsageError("no index.html in " + www_dir.string() + " (--www)");
    boost::system::error_code ec;
    const auto ip = asio::ip::make_address(address, ec);
    if (ec) throw CLI::ValidationError("--address", address + " is not an IP address");
    if (!ip.is_loopback()) spdlog::warn("listening on {}: anyone who reaches it sees the whole mission (no DDS access control here)", address);

    // Channels: every topic the recorder reads, then the viewer's.
    std::vector<fws::Channel> channels;
    std::map<std::string, std::uint32_t> channel_of;  // DDS topic or viewer topic -> id
    const auto add = [&](const std::string& key, const std::string& topic, const std::string& encoding, const std::string& type,
                         const std::string& schema, const std::string& schema_encoding) {
      const auto id = static_cast<std::uint32_t>(channels.size() + 1);
      channels.push_back({id, topic, encoding, type, schema, schema_encoding});
      channel_of[key] = id;
    };
    const auto add_cdr = [&](const std::string& dds_topic, const std::string& dds_type) {
      const std::string type = ros_type(dds_type);
      add(dds_topic, ros_topic(dds_topic), "cdr", type, std::string(msgs::ros2idl_schema(type)), "ros2idl");
    };
    for (auto id : roster) {
      add_cdr(m.topics.telemetry(id), msg::TrackerTelemetryPubSubType().getName());
      add_cdr(m.topics.truth(id), msg::SimTruthPubSubType().getName());
    }
    for (const auto& relay : relays) {
      add_cdr(m.topics.relay_state(relay), msg::RelayStatePubSubType().getName());
      add_cdr(m.topics.relay_estimates(relay), msg::TrackerEstimatePubSubType().getName());
      add_cdr(m.topics.relay_plan(relay), msg::RelayPlanPubSubType().getName());
    }
    add("scene", "/viewer/scene", "json", "foxglove.SceneUpdate", viewing::scene_update_jsonschema(), "jsonschema");
    std::optional<autopilot::LocalProjection> globe;
    if (m.config.origin) {
      globe.emplace(*m.config.origin);
      for (const auto& relay : relays) {
        add("fix:" + relay, "/" + relay + "/fix", "json", "foxglove.LocationFix", viewing::location_fix_jsonschema(), "jsonschema");
      }
      for (auto id : roster) {
        const std::string n = "tracker" + std::to_string(id);
        add("fix:" + n, "/" + n + "/fix", "json", "foxglove.LocationFix", viewing::location_fix_jsonschema(), "jsonschema");
      }
    }

    asio::io_context io;
    WsServer::Settings ws;
    ws.session_id = std::to_string(static_cast<long long>(wall_s() * 1000));
    ws.metadata = {{"mission", m.config.file}, {"scenario", m.config.scenario_id}, {"range_m", fmt::format("{:g}", m.config.range_m)},
                   {"steps", std::to_string(m.trajectory.steps())}, {"step_s", fmt::format("{:g}", m.trajectory.step_s)}};
    ws.www = www_dir;
    ws.max_rate_hz = max_rate_hz;
    std::unique_ptr<WsServer> listening;
    try {
      listening = std::make_unique<WsServer>(io, tcp::endpoint(ip, static_cast<std::uint16_t>(port)), ws, channels);
    } catch (const boost::system::system_error& e) {
      throw cli::UsageError(fmt::format("cannot listen on {}:{} ({}): choose another --port or --address", address, port, e.code().message()));
    }
    WsServer& server = *listening;
    std::thread io_thread([&] { io.run(); });
    // Stops and joins the server's thread on every way out, a throw included (a
    // joinable std::thread destroyed would terminate the process).
    struct Joiner {
      asio::io_context& io;
      std::thread& t;
      ~Joiner() {
        io.stop();
        if (t.joinable()) t.join();
      }
    } joiner{io, io_thread};
    // Printed for people and scripts (with --port 0 the port is only known now).
    spdlog::info("serving on http://{}:{}/ (browser) and ws://{}:{} (Foxglove, {}), {} channels", address, server.port(), address,
                 server.port(), fws::kSubprotocol, channels.size());

    auto p = join_mission(m, "viewer");
    transport::WaitLoop loop;
    std::vector<transport::Reader<msg::TrackerTelemetryPubSubType>> telemetry;
    std::vector<transport::Reader<msg::SimTruthPubSubType>> truth;
    for (auto id : roster) {
      telemetry.push_back(p->reader<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos));
      truth.push_back(p->reader<msg::SimTruthPubSubType>(m.topics.truth(id), transport::kTelemetryQos));
    }
    for (auto& r : telemetry) loop.attach(r);
    for (auto& r : truth) loop.attach(r);
    auto relay_in = relay_readers(*p, m, loop);
    auto clock = p->reader<msg::ClockTickPubSubType>(m.topics.clock(), transport::kClockQos);
    loop.attach(clock);

    const auto ns = mcap::timestamp_ns;
    std::map<std::int64_t, Partial> partial;
    const auto part_of = [&](std::int64_t k) -> Partial& { return partial.try_emplace(k, relays.size()).first->second; };
    bool relay_state_seen = false;  // none yet: nowhere to draw the relays
    sim::RowAssembler assembler(relays.size(), m.config.range_m, false);
    std::int64_t shown = -1, last_step = -1;
    long scenes = 0;
    // Draws the steps in order: step k once every relay's state and the first one's
    // estimates are in and every tracker's truth (the estimate stands in for a tracker
    // without truth, e.g. a PX4 airframe's before its first fix, and the scene says so),
    // or with what it has once nothing more can come for it: a relay state three steps
    // newer came, or every writer whose part is missing has left (a tracker that ended or
    // died, the relay; one never seen, once the clock has left). No wall-clock wait:
    // the last step is drawn whole once its truths are in, whatever the machine's load.
    // A relay without a state at k is drawn dead where it last was (the trace's rule); a
    // step no state reached holds every relay where it last was (and is not drawn before
    // any relay state came: nowhere to draw the relays).
    std::int64_t newest_state = -1;
    // Writers that have left: a reader matched once and matched no more. Read before the
    // samples are taken, so that everything such a writer sent is already in the reader.
    struct Presence {
      bool seen = false, gone = false;
      void update(int matched) {
        gone = seen && matched == 0;
        seen = seen || matched > 0;
      }
    };
    std::vector<Presence> truth_writer(roster.size()), state_writer(relays.size()), estimate_writer(relays.size());
    Presence clock_writer;
    const auto draw_ready = [&] {
      for (auto it = partial.begin(); it != partial.end();) {
        const auto& [k, part] = *it;
        const auto lead_it = std::find_if(part.state.begin(), part.state.end(), [](const auto& x) { return x.has_value(); });
        const auto lead = static_cast<std::size_t>(lead_it - part.state.begin());  // relays.size(): none
        const bool all_states = std::all_of(part.state.begin(), part.state.end(), [](const auto& x) { return x.has_value(); });
        const bool complete = all_states && part.estimates[lead].size() >= part.state[lead]->estimate_count() &&
                              part.truth.size() == roster.size();
        // Every writer whose part of step k is missing has left (or, the clock gone, never came).
        const auto left = [&](const Presence& w) { return w.gone || (!w.seen && clock_writer.gone); };
        const auto nothing_more = [&] {
          for (std::size_t r = 0; r < relays.size(); ++r) {
            if (!part.state[r] && !left(state_writer[r])) return false;
          }
          if (lead < relays.size() && part.estimates[lead].size() < part.state[lead]->estimate_count() && !left(estimate_writer[lead])) {
            return false;
          }
          for (std::size_t i = 0; i < roster.size(); ++i) {
            if (!part.truth.count(roster[i]) && !left(truth_writer[i])) return false;
          }
          return true;
        };
        const bool passed = newest_state - k >= 3 || nothing_more();
        if (!complete && !passed) break;  // in order: a later step waits for this one
        if (lead >= relays.size() && !relay_state_seen) {  // (a view that joined late: older truth than any relay state)
          it = partial.erase(it);
          continue;
        }
        relay_state_seen = relay_state_seen || lead < relays.size();
        // The row as the recorder builds it (sim/trace_row.hpp): held and dead relays, the
        // lead relay's estimates, fleet or single scoring. A tracker without truth at k is
        // drawn at its estimate (a PX4 airframe's before its first fix), and the scene says so.
        std::vector<sim::RelayPart> parts(relays.size());
        for (std::size_t r = 0; r < relays.size(); ++r) {
          if (const auto& st = part.state[r]) {
            parts[r].state = mobility::RelayState{{st->position_m()[0], st->position_m()[1]}, st->heading_rad(), st->speed_mps()};
          }
          for (auto id : roster) {
            const auto e = part.estimates[r].find(id);
            if (e == part.estimates[r].end()) {
              parts[r].estimates.emplace_back();
              continue;
            }
            const auto& x = e->second;
            parts[r].estimates.push_back(sim::EstimatePart{{x.position_m()[0], x.position_m()[1]},
                                                           m.run.relay.uncertainty_k_s * std::hypot(x.velocity_mps()[0], x.velocity_mps()[1]),
                                                           x.heard(), x.sample_age_s()});
          }
        }
        std::vector<mobility::Vec2> truths;
        std::vector<bool> truth_known;
        for (std::size_t i = 0; i < roster.size(); ++i) {
          const auto tr = part.truth.find(roster[i]);
          truth_known.push_back(tr != part.truth.end());
          mobility::Vec2 at = mobility::Vec2::Zero();
          if (tr != part.truth.end()) {
            at = {tr->second.position_m()[0], tr->second.position_m()[1]};
          } else if (lead < relays.size() && parts[lead].estimates[i]) {
            at = parts[lead].estimates[i]->position_m;
          }
          truths.push_back(at);
        }
        const sim::TraceRow row = assembler.row(static_cast<int>(k), static_cast<double>(k) * m.trajectory.step_s, truths, parts);
        viewing::StepView v = viewing::step_view(row, roster, m.config.range_m);
        v.step = k;
        v.relay_alive = part.state[0].has_value();
        for (std::size_t i = 0; i < v.trackers.size(); ++i) v.trackers[i].truth_known = truth_known[i];
        server.publish(channel_of.at("scene"), ns(v.t_s), viewing::scene_update_json(v));
        if (globe) {
          const double up = m.config.scenario.sensors.altitude_m;
          server.publish(channel_of.at("fix:" + relays[0]), ns(v.t_s), viewing::location_fix_json(v.t_s, relays[0], *globe, v.relay_m, up));
          for (const auto& r : v.more_relays) {
            server.publish(channel_of.at("fix:" + r.name), ns(v.t_s), viewing::location_fix_json(v.t_s, r.name, *globe, r.position_m, up));
          }
          for (const auto& t : v.trackers) {
            const std::string n = "tracker" + std::to_string(t.id);
            server.publish(channel_of.at("fix:" + n), ns(v.t_s), viewing::location_fix_json(v.t_s, n, *globe, t.truth_m, up));
          }
        }
        shown = std::max(shown, k);
        ++scenes;
        it = partial.erase(it);
      }
    };
    const auto drain = [&] {
      for (std::size_t i = 0; i < roster.size(); ++i) truth_writer[i].update(truth[i].matched());
      for (std::size_t r = 0; r < relays.size(); ++r) {
        state_writer[r].update(relay_in[r].state.matched());
        estimate_writer[r].update(relay_in[r].estimates.matched());
      }
      clock_writer.update(clock.matched());
      for (std::size_t i = 0; i < roster.size(); ++i) {
        std::vector<msg::TrackerTelemetry> tl;
        telemetry[i].take(tl);
        for (const auto& x : tl) server.publish(channel_of.at(m.topics.telemetry(roster[i])), ns(x.t_s()), to_cdr<msg::TrackerTelemetryPubSubType>(x));
        std::vector<msg::SimTruth> tr;
        truth[i].take(tr);
        for (const auto& x : tr) {
          server.publish(channel_of.at(m.topics.truth(roster[i])), ns(x.t_s()), to_cdr<msg::SimTruthPubSubType>(x));
          if (x.step() > shown) part_of(x.step()).truth[x.uav_id()] = x;
        }
      }
      for (std::size_t r = 0; r < relays.size(); ++r) {
        const std::string& relay = relays[r];
        std::vector<msg::RelayState> st;
        relay_in[r].state.take(st);
        for (const auto& x : st) {
          server.publish(channel_of.at(m.topics.relay_state(relay)), ns(x.t_s()), to_cdr<msg::RelayStatePubSubType>(x));
          if (x.step() > shown) part_of(x.step()).state[r] = x;
          newest_state = std::max(newest_state, x.step());
        }
        std::vector<msg::TrackerEstimate> es;
        relay_in[r].estimates.take(es);
        for (const auto& x : es) {
          server.publish(channel_of.at(m.topics.relay_estimates(relay)), ns(x.t_s()), to_cdr<msg::TrackerEstimatePubSubType>(x));
          if (x.step() > shown) part_of(x.step()).estimates[r][x.uav_id()] = x;
        }
        std::vector<msg::RelayPlan> pl;
        relay_in[r].plans.take(pl);
        for (const auto& x : pl) server.publish(channel_of.at(m.topics.relay_plan(relay)), ns(x.t_s()), to_cdr<msg::RelayPlanPubSubType>(x));
      }
      std::vector<msg::ClockTick> ticks;
      clock.take(ticks);
      for (const auto& t : ticks) {
        if (t.last()) last_step = t.step();
      }
      draw_ready();
    };
    spdlog::info("domain {}, {} trackers; showing the mission as it flies", m.config.domain_id, roster.size());
    long reported = -1;
    while (!stop_requested().load()) {
      loop.wait(std::chrono::milliseconds(200));
      drain();
      if (scenes / 500 != reported) {
        reported = scenes / 500;
        if (scenes > 0) spdlog::info("step {} shown ({} scenes, {} clients so far)", shown, scenes, server.clients_served());
      }
      // Over: the last tick's step shown, or the clock gone and nothing left to draw.
      if (exit_after && ((last_step >= 0 && shown >= last_step) || (clock_writer.gone && partial.empty()))) break;
    }
    spdlog::info("stopping: {} scenes shown, the last step {}; {} clients served", scenes, shown, server.clients_served());
    return stop_requested().load() ? signal_exit() : cli::kExitOk;
  });
}
