#include "uavrelay/mission/gate.hpp"

#include <algorithm>

namespace uavrelay::mission {

const char* to_string(GateVerdict v) {
  switch (v) {
    case GateVerdict::kQueued: return "queued";
    case GateVerdict::kWrongId: return "uav_id is not the topic's tracker";
    case GateVerdict::kFutureStep: return "step beyond the current step";
    case GateVerdict::kFutureStamp: return "t_s later than the mission time";
    case GateVerdict::kUnknownTopic: return "not a tracker of the mission";
  }
  return "?";
}

estimation::SampleVerdict counted_as(GateVerdict v) {
  switch (v) {
    case GateVerdict::kFutureStep: return estimation::SampleVerdict::kRejectedFutureStep;
    case GateVerdict::kFutureStamp: return estimation::SampleVerdict::kRejectedFutureStamp;
    default: return estimation::SampleVerdict::kRejectedUnknownId;
  }
}

TelemetryGate::TelemetryGate(GateSettings settings) : settings_(std::move(settings)) {
  for (UavId id : settings_.roster) trackers_[id];
}

bool TelemetryGate::expected(UavId id) const { return !settings_.expect || settings_.expect(id, step_); }

GateVerdict TelemetryGate::offer(const IncomingSample& s, std::int64_t newest_tick, double newest_tick_t_s) {
  const auto it = trackers_.find(s.topic_id);
  if (it == trackers_.end()) return GateVerdict::kUnknownTopic;
  if (s.sample.id != s.topic_id) return GateVerdict::kWrongId;
  if (s.step > newest_tick + settings_.future_step_tolerance) return GateVerdict::kFutureStep;
  // (a NaN stamp passes here: the filter bank refuses it as non-finite)
  if (s.sample.stamp_s > newest_tick_t_s + settings_.future_stamp_tolerance_s) return GateVerdict::kFutureStamp;
  Tracker& t = it->second;
  t.newest_step = std::max(t.newest_step, s.step);
  if (t.lost) {
    t.lost = false;
    events_.push_back({GateEvent::Kind::kBack, s.topic_id, s.step});
  }
  t.queue.push_back(s);
  return GateVerdict::kQueued;
}

void TelemetryGate::set_alive(UavId id, bool alive) {
  if (auto it = trackers_.find(id); it != trackers_.end()) it->second.alive = alive;
}

void TelemetryGate::begin_step(std::int64_t step, double now_s, bool behind) {
  step_ = step;
  deadline_s_ = behind ? now_s : now_s + settings_.wait_s;
}

bool TelemetryGate::ready(double now_s) {
  bool all = true;
  for (auto& [id, t] : trackers_) {
    if (t.lost || t.newest_step >= step_ || !expected(id)) continue;
    // A writer that died (liveliness lost) after it was heard is not waited for.
    if (!t.alive && t.newest_step >= 0) {
      t.lost = true;
      events_.push_back({GateEvent::Kind::kLostLiveliness, id, step_});
      continue;
    }
    all = false;
  }
  if (all) return true;
  if (now_s < deadline_s_) return false;
  for (auto& [id, t] : trackers_) {
    if (t.lost || t.newest_step >= step_ || !expected(id)) continue;
    t.lost = true;
    events_.push_back({GateEvent::Kind::kLostSilent, id, step_});
  }
  return true;
}

std::vector<bool> TelemetryGate::fuse(
    const std::function<estimation::SampleVerdict(const IncomingSample&)>& fuse_one) {
  std::vector<bool> out;
  for (UavId id : settings_.roster) {  // roster order, as the in-process engine
    Tracker& t = trackers_.at(id);
    bool heard = false;
    auto& q = t.queue;
    std::stable_sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
    std::vector<IncomingSample> later;
    for (const auto& s : q) {
      if (s.step > step_) {
        later.push_back(s);
        continue;
      }
      heard = (estimation::accepted(fuse_one(s)) && s.step == step_) || heard;
    }
    q = std::move(later);
    out.push_back(heard);
  }
  return out;
}

std::size_t TelemetryGate::awaiting() const {
  std::size_t n = 0;
  for (const auto& [id, t] : trackers_) n += (!t.lost && t.newest_step < step_ && expected(id)) ? 1 : 0;
  return n;
}

bool TelemetryGate::lost(UavId id) const {
  const auto it = trackers_.find(id);
  return it != trackers_.end() && it->second.lost;
}

std::vector<GateEvent> TelemetryGate::take_events() {
  std::vector<GateEvent> out;
  out.swap(events_);
  return out;
}

std::size_t TelemetryGate::queued() const {
  std::size_t n = 0;
  for (const auto& [id, t] : trackers_) n += t.queue.size();
  return n;
}

}  // namespace uavrelay::mission
