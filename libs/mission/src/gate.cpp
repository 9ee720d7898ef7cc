#include "uavrelay/mission/gate.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace uavrelay::mission {

const char* to_string(GateVerdict v) {
  switch (v) {
    case GateVerdict::kQueued: return "queued";
    case GateVerdict::kWrongId: return "uav_id is not the topic's tracker";
    case GateVerdict::kFutureStep: return "step beyond the current step";
    case GateVerdict::kFutureStamp: return "t_s later than the mission time";
    case GateVerdict::kUnknownTopic: return "not a tracker of the mission";
    case GateVerdict::kNotDelivered: return "not delivered by the radio";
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
  if (t.lost) {  // its process is heard again (whatever the radio does with the sample)
    t.lost = false;
    events_.push_back({GateEvent::Kind::kBack, s.topic_id, s.step});
  }
  std::optional<std::int64_t> arrival = s.step;
  if (settings_.radio) {
    arrival.reset();
    if (const auto a = t.arrival.find(s.step); a != t.arrival.end()) {
      if (!a->second) {
        t.arrival.erase(a);
        ++undelivered_;
        return GateVerdict::kNotDelivered;
      }
      arrival = a->second;
    } else if (decided_.count(s.step) != 0) {
      arrival = s.step;  // decided and done (a repeat of a fused sample): fused as a late one
    }
  }
  t.queue.push_back({s, arrival});
  return GateVerdict::kQueued;
}

bool TelemetryGate::decide(std::int64_t step, const std::vector<radio::Delivery>& deliveries) {
  if (deliveries.size() != settings_.roster.size()) throw std::invalid_argument("TelemetryGate::decide: one delivery per roster tracker");
  if (decided_.count(step) != 0 || step < step_) return false;  // a repeat, or a step already flown
  decided_.insert(step);
  for (std::size_t i = 0; i < deliveries.size(); ++i) {
    Tracker& t = trackers_.at(settings_.roster[i]);
    const auto& d = deliveries[i];
    std::optional<std::int64_t> arrival;
    if (d.delivered) arrival = step + d.delay_steps;
    bool queued = false;
    for (auto q = t.queue.begin(); q != t.queue.end();) {
      if (q->in.step != step || q->arrival_step) {
        ++q;
        continue;
      }
      queued = true;
      if (arrival) {
        q->arrival_step = arrival;
        ++q;
      } else {
        q = t.queue.erase(q);
        ++undelivered_;
      }
    }
    // Delivered samples are looked up again when due; a dropped one already queued is done.
    if (!queued || arrival) t.arrival[step] = arrival;
  }
  return true;
}

bool TelemetryGate::decided(std::int64_t step) const { return !settings_.radio || decided_.count(step) != 0; }

std::size_t TelemetryGate::missing(const Tracker& t) const {
  if (!settings_.radio) return t.newest_step >= step_ ? 0 : 1;
  std::size_t n = 0;
  for (const auto& [sent, arrival] : t.arrival) {
    if (!arrival || *arrival != step_) continue;
    const bool here = std::any_of(t.queue.begin(), t.queue.end(), [&, s = sent](const Queued& q) { return q.in.step == s; });
    n += here ? 0 : 1;
  }
  return n;
}

void TelemetryGate::set_alive(UavId id, bool alive) {
  if (auto it = trackers_.find(id); it != trackers_.end()) it->second.alive = alive;
}

void TelemetryGate::begin_step(std::int64_t step, double now_s, bool behind) {
  step_ = step;
  deadline_s_ = behind ? now_s : now_s + settings_.wait_s;
  // Decisions of samples that should have arrived long ago and never came (a tracker
  // process that died): forgotten, so the bookkeeping stays bounded.
  constexpr std::int64_t kForgetAfterSteps = 1024;
  decided_.erase(decided_.begin(), decided_.lower_bound(step - kForgetAfterSteps));
  for (auto& [id, t] : trackers_) {
    for (auto a = t.arrival.begin(); a != t.arrival.end();) {
      a = (a->first < step - kForgetAfterSteps) ? t.arrival.erase(a) : std::next(a);
    }
  }
}

bool TelemetryGate::ready(double now_s) {
  if (!decided(step_)) return false;  // radio: who is due is not known yet (the caller bounds this wait)
  bool all = true;
  for (auto& [id, t] : trackers_) {
    if (t.lost || missing(t) == 0 || !expected(id)) continue;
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
    if (t.lost || missing(t) == 0 || !expected(id)) continue;
    t.lost = true;
    events_.push_back({GateEvent::Kind::kLostSilent, id, step_});
  }
  return true;
}

std::vector<bool> TelemetryGate::fuse(
    const std::function<estimation::SampleVerdict(const IncomingSample&)>& fuse_one) {
  std::vector<bool> out;
  missed_.clear();
  for (UavId id : settings_.roster) {  // roster order, as the in-process engine
    Tracker& t = trackers_.at(id);
    bool heard = false;
    // Due now and not here: without a radio this step's own sample (exactly: a later
    // step's sample does not stand in for it); with one, each delivered sample due now.
    const bool here = settings_.radio ? missing(t) == 0 : std::any_of(t.queue.begin(), t.queue.end(), [&](const Queued& q) {
      return q.in.step == step_;
    });
    missed_.push_back(expected(id) && !here);
    auto& q = t.queue;
    std::stable_sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.in.step < b.in.step; });
    std::vector<Queued> later;
    for (const auto& s : q) {
      if (!s.arrival_step || *s.arrival_step > step_) {  // undecided, or still on its way
        later.push_back(s);
        continue;
      }
      if (settings_.radio) t.arrival.erase(s.in.step);
      heard = (estimation::accepted(fuse_one(s.in)) && *s.arrival_step == step_) || heard;
    }
    q = std::move(later);
    out.push_back(heard);
  }
  return out;
}

std::size_t TelemetryGate::awaiting() const {
  std::size_t n = decided(step_) ? 0 : 1;  // the radio's decision is one more arrival
  for (const auto& [id, t] : trackers_) n += (!t.lost && expected(id)) ? missing(t) : 0;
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
