#pragma once
// Playing a recording back as if live (uavrelay-view --replay): which recorded frames
// (one per step) are due at a wall time, at a rate, with pause, play, seek by step and
// a change of rate, as a page or a Foxglove client asks on /viewer/replay_control.
// Pure: wall time is passed in (seconds on any steady clock); the server draws and
// sends the frames it is told.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace uavrelay::viewing {

/// JSON on /viewer/replay_control: {"command": "play"}, {"command": "pause"},
/// {"command": "seek", "step": N}, {"command": "rate", "rate": X} (X from 0.01 to 10000).
struct ReplayCommand {
  enum class Kind { kPlay, kPause, kSeek, kRate };
  Kind kind = Kind::kPlay;
  std::int64_t step = 0;
  double rate = 1.0;
};
inline constexpr double kMinReplayRate = 0.01, kMaxReplayRate = 10000.0;
/// The command, or why it is refused (for a status message to the client).
[[nodiscard]] std::variant<ReplayCommand, std::string> parse_replay_command(const std::string& json);
/// The JSON Schema of the commands (the control channel's, for clients that publish).
[[nodiscard]] const std::string& replay_command_jsonschema();
/// The JSON Schema of state_json's messages (/viewer/replay).
[[nodiscard]] const std::string& replay_state_jsonschema();

class Player {
 public:
  /// `t_s` and `steps`: each frame's mission time (non-decreasing) and step, in order.
  /// Starts playing at `now_s`: frame 0 is due at once, frame i (t_i - t_0) / rate later.
  /// Throws std::invalid_argument for no frames, times that go back, a rate out of range.
  Player(std::vector<double> t_s, std::vector<std::int64_t> steps, double rate, double now_s);

  void apply(const ReplayCommand& c, double now_s);

  /// Frames reached since the last call: [from, to), to be passed in order (the trails
  /// grow over them) and the last one, to - 1, drawn. `restart`: the trails start again
  /// (a seek back); then `from` is 0. Nothing new: from == to.
  struct Reached {
    bool restart = false;
    std::size_t from = 0, to = 0;
  };
  Reached advance(double now_s);
  /// When the next frame is due (nullopt: paused, or the recording is over).
  [[nodiscard]] std::optional<double> next_due_s() const;

  [[nodiscard]] bool playing() const { return playing_; }
  [[nodiscard]] bool ended() const { return position_ == t_.size(); }
  [[nodiscard]] double rate() const { return rate_; }
  /// The step of the frame drawn last (-1: none yet).
  [[nodiscard]] std::int64_t step() const { return position_ == 0 ? -1 : steps_[position_ - 1]; }
  [[nodiscard]] std::size_t frames() const { return t_.size(); }
  /// {"playing", "ended", "rate", "step", "first_step", "last_step", "frames"} (/viewer/replay).
  [[nodiscard]] std::string state_json() const;

 private:
  [[nodiscard]] double due_s(std::size_t i) const { return anchor_wall_s_ + (t_[i] - anchor_t_s_) / rate_; }
  void anchor(double now_s);  ///< the next frame keeps its spacing from the last one drawn

  std::vector<double> t_;
  std::vector<std::int64_t> steps_;
  double rate_;
  bool playing_ = true;
  std::size_t position_ = 0;  ///< frames drawn (the next frame's index)
  std::size_t reported_ = 0;  ///< frames given out by advance
  bool restart_ = false;
  double anchor_wall_s_ = 0.0, anchor_t_s_ = 0.0;
};

}  // namespace uavrelay::viewing
