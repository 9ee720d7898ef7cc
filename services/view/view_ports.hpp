#pragma once
// The view's ports over Fast DDS and its WebSocket server (mission::ViewerPorts): every
// topic the recorder reads forwarded as a CDR channel with its ros2idl schema, the
// samples given to the view's step assembly, each step drawn as /viewer/scene
// (foxglove.SceneUpdate) and, with mission.origin, /<uav>/fix (foxglove.LocationFix).
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <memory>
#include <thread>

#include "../common/cdr.hpp"
#include "../common/service.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/mission/viewer_node.hpp"
#include "uavrelay/msgs/ros2idl_schemas.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/viewing/recording.hpp"
#include "uavrelay/viewing/scene.hpp"
#include "step_drawing.hpp"
#include "ws_server.hpp"

namespace uavrelay::services {

struct ViewOptions {
  std::string address = "127.0.0.1";
  int port = 8765;
  double max_rate_hz = 30.0;
  std::filesystem::path www;  ///< holds index.html (empty: default_www)
  std::size_t trail_steps = 0;  ///< trails of the last this many steps (0: the whole mission)
};

inline void add_view_options(CLI::App& app, ViewOptions& o, mission::ViewerSettings& s) {
  app.add_option("--address", o.address, "address to listen on (127.0.0.1: this host only; the view bypasses DDS access control)")
      ->capture_default_str();
  app.add_option("--port", o.port, "TCP port (0: any free one, printed)")->check(CLI::Range(0, 65535))->capture_default_str();
  app.add_option("--max-rate-hz", o.max_rate_hz, "messages per second per channel and client, at most (a slow client gets the newest)")
      ->check(cli::in_range(0.01, 1000.0, "Hz"))
      ->capture_default_str();
  app.add_option("--www", o.www, "directory of the browser page (default: the installed configs/viewer)");
  app.add_option("--trail-steps", o.trail_steps, "trails of the last this many steps (0: the whole mission)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  app.add_flag("--exit-after-mission", s.exit_after_mission, "exit once the mission's last step is shown (default: serve until stopped)");
}

// The www directory: the checkout's configs/viewer, or the installed share/uavrelay/viewer.
inline std::filesystem::path default_www(const char* argv0) {
  namespace fs = std::filesystem;
  const fs::path bin = fs::weakly_canonical(fs::path(argv0)).parent_path();
  for (const fs::path& p : {bin / "../share/uavrelay/viewer", bin / "../../configs/viewer", fs::path(UAVRELAY_SOURCE_DIR) / "configs/viewer"}) {
    if (fs::exists(p / "index.html")) return fs::weakly_canonical(p);
  }
  return bin / "../share/uavrelay/viewer";
}

class DdsViewerPorts final : public mission::ViewerPorts {
 public:
  /// Listens (a usage error, status 2, when it cannot), then joins the mission.
  DdsViewerPorts(const Mission& m, const ViewOptions& o)
      : m_(m), relays_(sim::relay_names(m.run.fleet.relays)), trails_(o.trail_steps), timeline_(m.trajectory.steps()) {
    boost::system::error_code ec;
    const auto ip = asio::ip::make_address(o.address, ec);
    if (ec) throw CLI::ValidationError("--address", o.address + " is not an IP address");
    if (!ip.is_loopback()) spdlog::warn("listening on {}: anyone who reaches it sees the whole mission (no DDS access control here)", o.address);
    add_channels();
    WsServer::Settings ws;
    ws.session_id = std::to_string(static_cast<long long>(wall_s() * 1000));
    ws.metadata = {{"mission", m.config.file}, {"scenario", m.config.scenario_id}, {"range_m", fmt::format("{:g}", m.config.range_m)},
                   {"steps", std::to_string(m.trajectory.steps())}, {"step_s", fmt::format("{:g}", m.trajectory.step_s)}};
    ws.www = o.www;
    ws.max_rate_hz = o.max_rate_hz;
    try {
      server_ = std::make_unique<WsServer>(io_, tcp::endpoint(ip, static_cast<std::uint16_t>(o.port)), ws, channels_);
    } catch (const boost::system::system_error& e) {
      throw cli::UsageError(fmt::format("cannot listen on {}:{} ({}): choose another --port or --address", o.address, o.port, e.code().message()));
    }
    io_thread_.t = std::thread([this] { io_.run(); });
    // Printed for people and scripts (with --port 0 the port is only known now).
    spdlog::info("serving on http://{}:{}/ (browser) and ws://{}:{} (Foxglove, {}), {} channels", o.address, server_->port(), o.address,
                 server_->port(), fws::kSubprotocol, channels_.size());
    p_ = join_mission(m, "viewer");
    for (auto id : m.trajectory.ids) {
      telemetry_.push_back(p_->reader<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos));
      truth_.push_back(p_->reader<msg::SimTruthPubSubType>(m.topics.truth(id), transport::kTelemetryQos));
    }
    for (auto& r : telemetry_) loop_.attach(r);
    for (auto& r : truth_) loop_.attach(r);
    relay_in_ = relay_readers(*p_, m, loop_);
    clock_.emplace(p_->reader<msg::ClockTickPubSubType>(m.topics.clock(), transport::kClockQos));
    loop_.attach(*clock_);
    // The step reports and health too (read, not shown): the view reads every topic the
    // mission's processes write, so it can be a declared observer (mission.observers) and
    // then draws every step with all its samples (docs/ros2.md).
    done_.emplace(p_->reader<msg::StepDonePubSubType>(m.topics.step_done(), transport::kStepDoneQos, m.step_done_history()));
    health_.emplace(p_->reader<msg::ProcessHealthPubSubType>(m.topics.health(), transport::kHealthQos, m.health_history()));
  }
  ~DdsViewerPorts() override = default;
  DdsViewerPorts(const DdsViewerPorts&) = delete;
  DdsViewerPorts& operator=(const DdsViewerPorts&) = delete;

  bool stop_requested() override { return services::stop_requested().load(); }
  void wait(double max_s) override { loop_.wait(std::chrono::microseconds(static_cast<long>(max_s * 1e6))); }
  long clients() override { return static_cast<long>(server_->clients_served()); }
  void say(Level level, const std::string& line) override { log_at(level, line); }

  void take(mission::ViewPresence& presence, mission::ViewerInput& in) override {
    const auto& roster = m_.trajectory.ids;
    presence.truth.clear();
    presence.states.clear();
    presence.estimates.clear();
    for (auto& r : truth_) presence.truth.push_back(r.matched());
    for (auto& r : relay_in_) {
      presence.states.push_back(r.state.matched());
      presence.estimates.push_back(r.estimates.matched());
    }
    presence.clock = clock_->matched();
    for (std::size_t i = 0; i < roster.size(); ++i) {
      forward<msg::TrackerTelemetryPubSubType>(telemetry_[i], m_.topics.telemetry(roster[i]), [](const auto&) {});
      forward<msg::SimTruthPubSubType>(truth_[i], m_.topics.truth(roster[i]), [&](const msg::SimTruth& x) { in.truth.push_back(to_truth_in(x)); });
    }
    for (std::size_t r = 0; r < relays_.size(); ++r) {
      const std::string& relay = relays_[r];
      forward<msg::RelayStatePubSubType>(relay_in_[r].state, m_.topics.relay_state(relay),
                                         [&](const msg::RelayState& x) { in.states.emplace_back(r, to_state_in(relay, x)); });
      forward<msg::TrackerEstimatePubSubType>(relay_in_[r].estimates, m_.topics.relay_estimates(relay),
                                              [&](const msg::TrackerEstimate& x) { in.estimates.emplace_back(r, to_estimate_in(relay, x)); });
      forward<msg::RelayPlanPubSubType>(relay_in_[r].plans, m_.topics.relay_plan(relay), [&](const msg::RelayPlan& x) {
        mission::PlanIn p{r, x.step(), {}};
        for (std::size_t i = 0; i < x.waypoints_x_m().size() && i < x.waypoints_y_m().size(); ++i) {
          p.positions_m.emplace_back(x.waypoints_x_m()[i], x.waypoints_y_m()[i]);
        }
        in.plans.push_back(std::move(p));
      });
    }
    std::vector<msg::StepDone> reports;
    done_->take(reports);
    std::vector<msg::ProcessHealth> health;
    health_->take(health);
    std::vector<msg::ClockTick> ticks;
    clock_->take(ticks);
    for (const auto& t : ticks) {
      if (t.last()) in.last_step = t.step();
    }
  }

  void show(const mission::ViewStep& s) override {
    const auto ns = mcap::timestamp_ns;
    viewing::StepView v = draw_step(s, m_.trajectory.ids, m_.config.range_m, relays_);
    trails_.add(v);
    timeline_.add(v);
    server_->publish(channel_of_.at("scene"), ns(v.t_s), viewing::scene_update_json(v));
    // The whole timeline each step: a page that joins late gets it at once (the newest message).
    server_->publish(channel_of_.at("timeline"), ns(v.t_s), timeline_.json());
    if (!globe_) return;
    for (auto& [key, fix] : fixes(v, relays_[0], *globe_, m_.config.scenario.sensors.altitude_m)) {
      server_->publish(channel_of_.at(key), ns(v.t_s), std::move(fix));
    }
  }

 private:
  // Channels: every topic the recorder reads, then the viewer's.
  void add(const std::string& key, const std::string& topic, const std::string& encoding, const std::string& type,
           const std::string& schema, const std::string& schema_encoding) {
    const auto id = static_cast<std::uint32_t>(channels_.size() + 1);
    channels_.push_back({id, topic, encoding, type, schema, schema_encoding});
    channel_of_[key] = id;
  }
  void add_cdr(const std::string& dds_topic, const std::string& dds_type) {
    const std::string type = ros_type(dds_type);
    add(dds_topic, ros_topic(dds_topic), "cdr", type, std::string(msgs::ros2idl_schema(type)), "ros2idl");
  }
  void add_channels() {
    for (auto id : m_.trajectory.ids) {
      add_cdr(m_.topics.telemetry(id), msg::TrackerTelemetryPubSubType().getName());
      add_cdr(m_.topics.truth(id), msg::SimTruthPubSubType().getName());
    }
    for (const auto& relay : relays_) {
      add_cdr(m_.topics.relay_state(relay), msg::RelayStatePubSubType().getName());
      add_cdr(m_.topics.relay_estimates(relay), msg::TrackerEstimatePubSubType().getName());
      add_cdr(m_.topics.relay_plan(relay), msg::RelayPlanPubSubType().getName());
    }
    add("scene", "/viewer/scene", "json", "foxglove.SceneUpdate", viewing::scene_update_jsonschema(), "jsonschema");
    add("timeline", "/viewer/timeline", "json", "uavrelay.Timeline", viewing::timeline_jsonschema(), "jsonschema");
    if (!m_.config.origin) return;
    globe_.emplace(*m_.config.origin);
    for (const auto& relay : relays_) {
      add("fix:" + relay, "/" + relay + "/fix", "json", "foxglove.LocationFix", viewing::location_fix_jsonschema(), "jsonschema");
    }
    for (auto id : m_.trajectory.ids) {
      const std::string n = "tracker" + std::to_string(id);
      add("fix:" + n, "/" + n + "/fix", "json", "foxglove.LocationFix", viewing::location_fix_jsonschema(), "jsonschema");
    }
  }
  // Every sample waiting on `reader`: out on its CDR channel, then to `use`.
  template <class PubSub, class Reader, class Use>
  void forward(Reader& reader, const std::string& topic, Use&& use) {
    std::vector<typename PubSub::type> got;
    reader.take(got);
    for (const auto& x : got) {
      server_->publish(channel_of_.at(topic), mcap::timestamp_ns(x.t_s()), to_cdr<PubSub>(x));
      use(x);
    }
  }

  const Mission& m_;
  std::vector<std::string> relays_;
  std::vector<fws::Channel> channels_;
  std::map<std::string, std::uint32_t> channel_of_;  ///< DDS topic or viewer key -> channel id
  std::optional<autopilot::LocalProjection> globe_;
  viewing::TrailKeeper trails_;
  viewing::Timeline timeline_;
  asio::io_context io_;
  std::unique_ptr<WsServer> server_;
  // Stops and joins the server's thread on every way out, a throw in the constructor
  // included (a joinable std::thread destroyed would terminate the process).
  struct IoThread {
    asio::io_context& io;
    std::thread t;
    ~IoThread() {
      io.stop();
      if (t.joinable()) t.join();
    }
  } io_thread_{io_, {}};
  std::unique_ptr<transport::Participant> p_;
  transport::WaitLoop loop_;
  std::vector<transport::Reader<msg::TrackerTelemetryPubSubType>> telemetry_;
  std::vector<transport::Reader<msg::SimTruthPubSubType>> truth_;
  std::vector<RelayReaders> relay_in_;
  std::optional<transport::Reader<msg::ClockTickPubSubType>> clock_;
  std::optional<transport::Reader<msg::StepDonePubSubType>> done_;
  std::optional<transport::Reader<msg::ProcessHealthPubSubType>> health_;
};

}  // namespace uavrelay::services
