#pragma once
// uavrelay-view --replay FILE: a recording served to the page and to Foxglove clients as
// if live (replay_source.hpp reads it; viewing::Player paces it). Clients may pause,
// play, seek by step and change the rate by publishing JSON on /viewer/replay_control
// (the Foxglove WebSocket protocol's clientPublish; the page's controls do it); the
// server sends Time messages at each step drawn (capability time), the whole timeline
// from step 0, and the replay's state on /viewer/replay.
#include <condition_variable>
#include <deque>
#include <mutex>

#include "replay_source.hpp"
#include "view_ports.hpp"

namespace uavrelay::services {

struct ReplayOptions {
  std::filesystem::path file;  ///< empty: a live view
  double rate = 1.0;           ///< mission seconds per wall second
  bool start_paused = false;
};

inline void add_replay_options(CLI::App& app, ReplayOptions& r) {
  app.add_option("--replay", r.file, "serve this recording as if live instead of a mission (mission.mcap, mission.viewer.mcap, "
                                     "or uavrelay-experiment --mcap's viewer files)")
      ->check(CLI::ExistingFile);
  app.add_option("--rate", r.rate, "replay speed: mission seconds per second (the page and clients can change it)")
      ->check(cli::in_range(viewing::kMinReplayRate, viewing::kMaxReplayRate, "x"))
      ->capture_default_str();
  app.add_flag("--paused", r.start_paused, "start the replay paused at its first step");
}

/// Commands from the server's thread to the replay loop.
class CommandQueue {
 public:
  void push(viewing::ReplayCommand c) {
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(c);
    }
    cv_.notify_one();
  }
  std::deque<viewing::ReplayCommand> take() {
    const std::lock_guard lock(mutex_);
    return std::exchange(queue_, {});
  }
  /// Until a command comes or `max_s` passed.
  void wait(double max_s) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(std::max(0.0, max_s)), [&] { return !queue_.empty(); });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<viewing::ReplayCommand> queue_;
};

/// Serves the replay until stopped, or (exit_after_mission) its last step is drawn:
/// then 0, or 3 when the file was incomplete.
inline int run_replay(const ReplayOptions& r, const ViewOptions& o, bool exit_after_mission) {
  const ReplaySource src = [&] {
    try {
      return load_replay(r.file);
    } catch (const mcap::ReadError& e) {  // a file that cannot be replayed: a usage error (status 2), said before serving
      throw cli::UsageError(std::string("--replay: ") + e.what());
    }
  }();
  if (!src.complete) spdlog::warn("{}", src.incomplete_note);
  CommandQueue commands;
  boost::system::error_code ec;
  const auto ip = asio::ip::make_address(o.address, ec);
  if (ec) throw CLI::ValidationError("--address", o.address + " is not an IP address");
  WsServer::Settings ws;
  ws.name = "uavrelay-view (replay)";
  ws.session_id = std::to_string(static_cast<long long>(wall_s() * 1000));
  ws.www = o.www;
  ws.max_rate_hz = o.max_rate_hz;
  ws.metadata = {{"replay", "true"}, {"file", src.file}, {"kind", src.kind},
                 {"steps", std::to_string(src.timeline.codes().size())}, {"complete", src.complete ? "true" : "false"}};
  if (src.info) {
    ws.metadata["scenario"] = src.info->scenario;
    ws.metadata["range_m"] = fmt::format("{:g}", src.info->range_m);
    ws.metadata["step_s"] = fmt::format("{:g}", src.info->step_s);
  } else if (!src.frames.empty()) {
    ws.metadata["range_m"] = fmt::format("{:g}", src.frames.front().view.range_m);
  }
  ws.capabilities = {"clientPublish", "time"};
  ws.client_topics = {"/viewer/replay_control"};
  ws.on_publish = [&commands](const std::string&, const std::string& payload) -> std::string {
    auto c = viewing::parse_replay_command(payload);
    if (const auto* why = std::get_if<std::string>(&c)) return *why;
    commands.push(std::get<viewing::ReplayCommand>(c));
    return {};
  };
  asio::io_context io;
  std::unique_ptr<WsServer> server;
  try {
    server = std::make_unique<WsServer>(io, tcp::endpoint(ip, static_cast<std::uint16_t>(o.port)), ws, src.channels);
  } catch (const boost::system::system_error& e) {
    throw cli::UsageError(fmt::format("cannot listen on {}:{} ({}): choose another --port or --address", o.address, o.port, e.code().message()));
  }
  std::thread io_thread([&io] { io.run(); });
  struct Join {
    asio::io_context& io;
    std::thread& t;
    ~Join() {
      io.stop();
      if (t.joinable()) t.join();
    }
  } join{io, io_thread};
  spdlog::info("serving on http://{}:{}/ (browser) and ws://{}:{} (Foxglove, {}), {} channels", o.address, server->port(), o.address,
               server->port(), fws::kSubprotocol, src.channels.size());
  spdlog::info("replaying {} ({}): {} steps, {} to {}, at x{:g}", src.file, src.kind, src.frames.size(), src.frames.front().view.step,
               src.frames.back().view.step, r.rate);

  std::vector<double> times;
  std::vector<std::int64_t> steps;
  for (const auto& f : src.frames) {
    times.push_back(f.view.t_s);
    steps.push_back(f.view.step);
  }
  const auto now = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  viewing::Player player(times, steps, r.rate, now());
  if (r.start_paused) {
    player.apply({viewing::ReplayCommand::Kind::kPause}, now());
    player.apply({viewing::ReplayCommand::Kind::kSeek, src.frames.front().view.step, 1.0}, now());
  }
  viewing::TrailKeeper trails(o.trail_steps);
  const std::uint64_t t0 = src.frames.front().log_time_ns;
  server->publish(src.channel_of.at("timeline"), t0, src.timeline.json());  // the whole mission at once
  std::string last_state;
  long drawn = 0;
  std::uint64_t shown_ns = t0;
  while (!services::stop_requested().load()) {
    for (const auto& c : commands.take()) player.apply(c, now());
    const auto reached = player.advance(now());
    if (reached.restart) trails = viewing::TrailKeeper(o.trail_steps);
    if (reached.to > reached.from) {
      // Passed over: their positions join the trails; of their messages the newest per
      // channel is sent (a client sees the newest anyway).
      std::map<std::uint32_t, std::pair<std::uint64_t, const std::string*>> newest;
      for (std::size_t i = reached.from; i < reached.to; ++i) {
        const ReplayFrame& f = src.frames[i];
        for (const auto& [ch, t, payload] : f.messages) newest[ch] = {t, &payload};
        if (i + 1 < reached.to) trails.pass(f.view);
      }
      for (const auto& [ch, m] : newest) server->publish(ch, m.first, *m.second);
      const ReplayFrame& f = src.frames[reached.to - 1];
      viewing::StepView v = f.view;
      trails.add(v);
      server->publish(src.channel_of.at("scene"), f.log_time_ns, f.scene ? viewing::with_trails(*f.scene, v) : viewing::scene_update_json(v));
      server->publish_time(f.log_time_ns);
      ++drawn;
      shown_ns = f.log_time_ns;
      if (drawn % 500 == 0) spdlog::info("step {} of {} drawn", v.step, src.frames.back().view.step);
    }
    if (const std::string state = player.state_json(); state != last_state) {
      server->publish(src.channel_of.at("replay"), shown_ns, state);
      last_state = state;
    }
    if (player.ended() && exit_after_mission) {
      spdlog::info("stopping: the replay's last step, {}, drawn; {} clients served", player.step(), server->clients_served());
      if (!src.complete) spdlog::warn("{}", src.incomplete_note);
      return src.complete ? cli::kExitOk : cli::kExitIncomplete;
    }
    const auto due = player.next_due_s();
    commands.wait(due ? std::min(*due - now(), 0.2) : 0.2);
  }
  spdlog::info("stopping: the replay at step {}; {} clients served", player.step(), server->clients_served());
  return signal_exit();
}

}  // namespace uavrelay::services
