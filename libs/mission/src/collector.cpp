#include "uavrelay/mission/collector.hpp"

#include <algorithm>

namespace uavrelay::mission {

std::string truth_source(UavId id) { return "truth" + std::to_string(id); }

StepCollector::StepCollector(CollectorSettings settings) : settings_(std::move(settings)) {
  for (const auto& r : settings_.relays) sources_[r];
  for (UavId id : settings_.roster) sources_[truth_source(id)];
}

std::optional<std::size_t> StepCollector::relay_index(const std::string& r) const {
  const auto it = std::find(settings_.relays.begin(), settings_.relays.end(), r);
  if (it == settings_.relays.end()) return std::nullopt;
  return static_cast<std::size_t>(it - settings_.relays.begin());
}

std::optional<std::size_t> StepCollector::tracker_index(UavId id) const {
  const auto it = std::find(settings_.roster.begin(), settings_.roster.end(), id);
  if (it == settings_.roster.end()) return std::nullopt;
  return static_cast<std::size_t>(it - settings_.roster.begin());
}

StepCollector::Pending& StepCollector::at(std::int64_t step) {
  auto [it, fresh] = pending_.try_emplace(step);
  if (fresh) {
    it->second.relay.resize(settings_.relays.size());
    it->second.estimates.assign(settings_.relays.size(), std::vector<std::optional<EstimateIn>>(settings_.roster.size()));
    it->second.truth.resize(settings_.roster.size());
  }
  return it->second;
}

void StepCollector::heard(const std::string& source, std::int64_t step) {
  Source& s = sources_[source];
  if (s.lost && (s.back_from < 0 || step < s.back_from)) s.back_from = step;
}

bool StepCollector::waits_for(const std::string& source, std::int64_t step) const {
  const auto it = sources_.find(source);
  if (it == sources_.end() || !it->second.lost) return true;
  return it->second.back_from >= 0 && step >= it->second.back_from;
}

void StepCollector::offer(const TruthIn& t) {
  const auto i = tracker_index(t.id);
  if (!i || t.step < 0) return;
  if (t.step < next_) {
    ++late_;
    return;
  }
  at(t.step).truth[*i] = t;
  heard(truth_source(t.id), t.step);
}

void StepCollector::offer(const RelayStateIn& s) {
  const auto r = relay_index(s.relay);
  if (!r || s.step < 0) return;
  if (s.step < next_) {
    ++late_;
    return;
  }
  at(s.step).relay[*r] = s;
  heard(s.relay, s.step);
}

void StepCollector::offer(const EstimateIn& e) {
  const auto r = relay_index(e.relay);
  const auto i = tracker_index(e.id);
  if (!r || !i || e.step < 0) return;
  if (e.step < next_) {
    ++late_;
    return;
  }
  at(e.step).estimates[*r][*i] = e;
}

void StepCollector::on_tick(std::int64_t step, double now_s) {
  if (step <= newest_tick_) return;
  if (newest_tick_ < next_ && step >= next_) due_since_s_ = now_s;  // the next step just became due
  newest_tick_ = step;
}

CollectedStep StepCollector::emit(bool expired) {
  const std::int64_t k = next_;
  Pending& p = at(k);
  CollectedStep out;
  out.step = k;
  out.relay = std::move(p.relay);
  out.estimates = std::move(p.estimates);
  out.truth = std::move(p.truth);
  pending_.erase(k);
  for (std::size_t r = 0; r < settings_.relays.size(); ++r) {
    const std::string& name = settings_.relays[r];
    const std::string prefix = settings_.relays.size() == 1 ? "" : name + "_";
    if (!out.relay[r]) {
      out.missing.push_back(prefix + "relay_state");
    } else {
      const auto have = std::count_if(out.estimates[r].begin(), out.estimates[r].end(), [](const auto& e) { return e.has_value(); });
      if (static_cast<std::uint32_t>(have) < out.relay[r]->estimate_count) out.missing.push_back(prefix + "relay_estimates");
    }
  }
  for (std::size_t i = 0; i < settings_.roster.size(); ++i) {
    if (!out.truth[i]) out.missing.push_back(truth_source(settings_.roster[i]));
  }
  // Sources missing at the end of a whole wait are lost; delivered ones are back.
  for (auto& [name, s] : sources_) {
    bool delivered = false;
    if (auto r = relay_index(name)) delivered = out.relay[*r].has_value();
    for (std::size_t i = 0; i < settings_.roster.size(); ++i)
      if (name == truth_source(settings_.roster[i])) delivered = out.truth[i].has_value();
    if (delivered && s.lost) {
      s.lost = false;
      s.back_from = -1;
      events_.push_back({CollectorEvent::Kind::kBack, name, k});
    } else if (!delivered && !s.lost && expired) {
      s.lost = true;
      s.back_from = -1;
      // data of later steps may already be here: it counts as delivered again
      for (const auto& [step, later] : pending_) {
        bool got = false;
        if (auto r = relay_index(name)) got = later.relay[*r].has_value();
        for (std::size_t i = 0; i < settings_.roster.size(); ++i)
          if (name == truth_source(settings_.roster[i])) got = later.truth[i].has_value();
        if (got) {
          s.back_from = step;
          break;
        }
      }
      events_.push_back({CollectorEvent::Kind::kLost, name, k});
    }
  }
  ++next_;
  return out;
}

std::optional<CollectedStep> StepCollector::poll(double now_s) {
  if (next_ > newest_tick_) return std::nullopt;  // not due yet
  const auto it = pending_.find(next_);
  bool complete = it != pending_.end();
  if (complete) {
    const Pending& p = it->second;
    for (std::size_t r = 0; r < settings_.relays.size() && complete; ++r) {
      const std::string& name = settings_.relays[r];
      if (!waits_for(name, next_)) continue;
      if (!p.relay[r]) {
        complete = false;
      } else {
        const auto have = std::count_if(p.estimates[r].begin(), p.estimates[r].end(), [](const auto& e) { return e.has_value(); });
        complete = static_cast<std::uint32_t>(have) >= p.relay[r]->estimate_count;
      }
    }
    for (std::size_t i = 0; i < settings_.roster.size() && complete; ++i) {
      if (waits_for(truth_source(settings_.roster[i]), next_) && !p.truth[i]) complete = false;
    }
  } else {
    // nothing at all for this step: complete only if every source is lost
    complete = std::none_of(sources_.begin(), sources_.end(), [&](const auto& s) { return waits_for(s.first, next_); });
  }
  const bool expired = now_s - due_since_s_ >= settings_.wait_s;
  if (!complete && !expired) return std::nullopt;
  CollectedStep out = emit(!complete);
  due_since_s_ = now_s;  // the wait of the next step starts now
  return out;
}

std::vector<CollectedStep> StepCollector::drain_due() {
  std::vector<CollectedStep> out;
  while (next_ <= newest_tick_) out.push_back(emit(false));
  return out;
}

std::vector<CollectorEvent> StepCollector::take_events() {
  std::vector<CollectorEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace uavrelay::mission
