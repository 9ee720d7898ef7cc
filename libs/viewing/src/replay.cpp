#include "uavrelay/viewing/replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace uavrelay::viewing {

using nlohmann::json;

std::variant<ReplayCommand, std::string> parse_replay_command(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::string("a replay command is a JSON object");
  if (!j.contains("command") || !j["command"].is_string()) return std::string(R"(a replay command needs "command": "play", "pause", "seek" or "rate")");
  const std::string c = j["command"];
  ReplayCommand out;
  if (c == "play") {
    out.kind = ReplayCommand::Kind::kPlay;
  } else if (c == "pause") {
    out.kind = ReplayCommand::Kind::kPause;
  } else if (c == "seek") {
    if (!j.contains("step") || !j["step"].is_number_integer() || j["step"].get<std::int64_t>() < 0) return std::string(R"(seek needs "step", a step number >= 0)");
    out.kind = ReplayCommand::Kind::kSeek;
    out.step = j["step"].get<std::int64_t>();
  } else if (c == "rate") {
    if (!j.contains("rate") || !j["rate"].is_number()) return std::string(R"(rate needs "rate", a number)");
    const double r = j["rate"].get<double>();
    if (!(r >= kMinReplayRate && r <= kMaxReplayRate)) return std::string("rate must be from 0.01 to 10000");
    out.kind = ReplayCommand::Kind::kRate;
    out.rate = r;
  } else {
    return "unknown replay command \"" + c + "\" (play, pause, seek, rate)";
  }
  return out;
}

const std::string& replay_command_jsonschema() {
  static const std::string s =
      R"({"title":"uavrelay.ReplayCommand","type":"object","required":["command"],"properties":{)"
      R"("command":{"enum":["play","pause","seek","rate"]},"step":{"type":"integer","minimum":0},)"
      R"("rate":{"type":"number","minimum":0.01,"maximum":10000}}})";
  return s;
}

const std::string& replay_state_jsonschema() {
  static const std::string s =
      R"({"title":"uavrelay.ReplayState","type":"object","properties":{"playing":{"type":"boolean"},"ended":{"type":"boolean"},)"
      R"j("rate":{"type":"number"},"step":{"type":"integer","description":"the step drawn last (-1: none)"},)j"
      R"("first_step":{"type":"integer"},"last_step":{"type":"integer"},"frames":{"type":"integer"}}})";
  return s;
}

Player::Player(std::vector<double> t_s, std::vector<std::int64_t> steps, double rate, double now_s)
    : t_(std::move(t_s)), steps_(std::move(steps)), rate_(rate) {
  if (t_.empty() || t_.size() != steps_.size()) throw std::invalid_argument("a replay needs one time and one step per frame, and a frame");
  if (!std::is_sorted(t_.begin(), t_.end())) throw std::invalid_argument("a replay's frame times must not go back");
  if (!(rate >= kMinReplayRate && rate <= kMaxReplayRate)) throw std::invalid_argument("a replay rate from 0.01 to 10000");
  anchor_wall_s_ = now_s;
  anchor_t_s_ = t_.front();
}

void Player::anchor(double now_s) {
  anchor_wall_s_ = now_s;
  anchor_t_s_ = position_ == 0 ? t_.front() : t_[position_ - 1];
}

void Player::apply(const ReplayCommand& c, double now_s) {
  switch (c.kind) {
    case ReplayCommand::Kind::kPause:
      playing_ = false;
      break;
    case ReplayCommand::Kind::kPlay:
      if (ended()) {  // play at the end: from the start again
        position_ = 0;
        restart_ = true;
      }
      playing_ = true;
      anchor(now_s);
      break;
    case ReplayCommand::Kind::kSeek: {
      // The first frame at or after the step (the last frame past the end).
      const auto it = std::lower_bound(steps_.begin(), steps_.end(), c.step);
      const std::size_t target = std::min<std::size_t>(static_cast<std::size_t>(it - steps_.begin()), t_.size() - 1);
      if (target + 1 <= reported_) restart_ = true;  // back (or the same frame again): the trails start over
      position_ = target + 1;                        // drawn now, paused or not
      anchor(now_s);
      break;
    }
    case ReplayCommand::Kind::kRate:
      rate_ = c.rate;
      anchor(now_s);
      break;
  }
}

Player::Reached Player::advance(double now_s) {
  while (playing_ && position_ < t_.size() && due_s(position_) <= now_s) ++position_;
  Reached r{restart_, restart_ ? 0 : reported_, position_};
  restart_ = false;
  reported_ = position_;
  return r;
}

std::optional<double> Player::next_due_s() const {
  if (!playing_ || ended()) return std::nullopt;
  return due_s(position_);
}

std::string Player::state_json() const {
  return json{{"playing", playing_ && !ended()}, {"ended", ended()},          {"rate", rate_},
              {"step", step()},                  {"first_step", steps_.front()}, {"last_step", steps_.back()},
              {"frames", t_.size()}}
      .dump();
}

}  // namespace uavrelay::viewing
