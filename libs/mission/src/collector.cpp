#include "uavrelay/mission/collector.hpp"

#include <algorithm>

namespace uavrelay::mission {

std::string truth_source(UavId id) { return "truth" + std::to_string(id); }

StepCollector::StepCollector(CollectorSettings settings) : settings_(std::move(settings)), empty_(blank()) {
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

StepCollector::Pending* StepCollector::accept(std::int64_t step) {
  if (step < 0) return nullptr;
  if (step < next_) {
    ++late_;
    return nullptr;
  }
  auto [it, fresh] = pending_.try_emplace(step, empty_);
  return &it->second;
}

StepCollector::Pending StepCollector::blank() const {
  Pending p;
  p.relay.resize(settings_.relays.size());
  p.estimates.assign(settings_.relays.size(), std::vector<std::optional<EstimateIn>>(settings_.roster.size()));
  p.truth.resize(settings_.roster.size());
  return p;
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

bool StepCollector::delivered(const Pending& p, const std::string& source) const {
  if (const auto r = relay_index(source)) return p.relay[*r].has_value();
  for (std::size_t i = 0; i < settings_.roster.size(); ++i)
    if (source == truth_source(settings_.roster[i])) return p.truth[i].has_value();
  return false;
}

const StepCollector::Pending& StepCollector::next_pending() const {
  const auto it = pending_.find(next_);
  return it != pending_.end() ? it->second : empty_;
}

namespace {
std::size_t estimates_present(const std::vector<std::optional<EstimateIn>>& est) {
  return static_cast<std::size_t>(std::count_if(est.begin(), est.end(), [](const auto& e) { return e.has_value(); }));
}
// The relay's state counts its estimates: all of them must be there too.
bool estimates_complete(const std::optional<RelayStateIn>& state, const std::vector<std::optional<EstimateIn>>& est) {
  return state && estimates_present(est) >= state->estimate_count;
}
}  // namespace

bool StepCollector::complete(const Pending& p, std::int64_t step) const {
  for (const auto& [name, s] : sources_) {
    if (waits_for(name, step) && !delivered(p, name)) return false;
  }
  for (std::size_t r = 0; r < settings_.relays.size(); ++r) {
    if (p.relay[r] && !estimates_complete(p.relay[r], p.estimates[r])) return false;
  }
  return true;
}

void StepCollector::offer(const TruthIn& t) {
  const auto i = tracker_index(t.id);
  if (!i || t.step < 0) return;
  // A source is alive even when its data comes too late for its step: wait for it
  // again from the next step to be written, or it would stay lost while it lags.
  heard(truth_source(t.id), std::max(t.step, next_));
  if (Pending* p = accept(t.step)) p->truth[*i] = t;
}

void StepCollector::offer(const RelayStateIn& s) {
  const auto r = relay_index(s.relay);
  if (!r || s.step < 0) return;
  heard(s.relay, std::max(s.step, next_));
  if (Pending* p = accept(s.step)) p->relay[*r] = s;
}

void StepCollector::offer(const EstimateIn& e) {
  const auto r = relay_index(e.relay);
  const auto i = tracker_index(e.id);
  if (!r || !i) return;
  if (Pending* p = accept(e.step)) p->estimates[*r][*i] = e;
}

void StepCollector::on_tick(std::int64_t step, double now_s) {
  if (step <= newest_tick_) return;
  if (newest_tick_ < next_ && step >= next_) due_since_s_ = now_s;  // the next step just became due
  newest_tick_ = step;
}

CollectedStep StepCollector::emit(bool expired) {
  const std::int64_t k = next_;
  Pending p = empty_;
  if (auto it = pending_.find(k); it != pending_.end()) {
    p = std::move(it->second);
    pending_.erase(it);
  }
  ++next_;
  CollectedStep out;
  out.step = k;
  std::set<std::uint32_t> plans_missed;  // (two relays may miss the same one: named once)
  for (std::size_t r = 0; r < settings_.relays.size(); ++r) {
    // "relay_state" with one relay, "relay2_state" with several.
    const std::string& name = settings_.relays.size() == 1 ? std::string("relay") : settings_.relays[r];
    if (!p.relay[r]) {
      out.missing.push_back(name + "_state");
      continue;
    }
    if (!estimates_complete(p.relay[r], p.estimates[r])) out.missing.push_back(name + "_estimates");
    if (settings_.telemetry_must_arrive) {
      for (UavId id : p.relay[r]->missed) out.missing.push_back(name + "_telemetry" + std::to_string(id));
      for (std::uint32_t j : p.relay[r]->missed_plans) plans_missed.insert(j);
    }
  }
  for (std::uint32_t j : plans_missed) out.missing.push_back("relay" + std::to_string(j) + "_plan");
  for (std::size_t i = 0; i < settings_.roster.size(); ++i) {
    if (!p.truth[i]) out.missing.push_back(truth_source(settings_.roster[i]));
  }
  // Sources missing at the end of a whole wait are lost; delivered ones are back.
  for (auto& [name, s] : sources_) {
    const bool got = delivered(p, name);
    if (got && s.lost) {
      s.lost = false;
      s.back_from = -1;
      events_.push_back({CollectorEvent::Kind::kBack, name, k});
    } else if (!got && !s.lost && expired) {
      s.lost = true;
      s.back_from = -1;
      for (const auto& [step, later] : pending_) {  // data of later steps may already be here
        if (delivered(later, name)) {
          s.back_from = step;
          break;
        }
      }
      events_.push_back({CollectorEvent::Kind::kLost, name, k});
    }
  }
  out.relay = std::move(p.relay);
  out.estimates = std::move(p.estimates);
  out.truth = std::move(p.truth);
  return out;
}

std::optional<CollectedStep> StepCollector::poll(double now_s) {
  if (next_ > newest_tick_) return std::nullopt;  // not due yet
  const bool done = complete(next_pending(), next_);
  const bool expired = now_s - due_since_s_ >= settings_.wait_s;
  if (!done && !expired) return std::nullopt;
  CollectedStep out = emit(!done);
  due_since_s_ = now_s;  // the wait of the next step starts now
  return out;
}

std::size_t StepCollector::awaiting() const {
  if (next_ > newest_tick_) return 0;
  const Pending& p = next_pending();
  std::size_t n = 0;
  for (std::size_t r = 0; r < settings_.relays.size(); ++r) {
    if (!waits_for(settings_.relays[r], next_)) continue;
    const std::size_t have = estimates_present(p.estimates[r]);
    const std::size_t want = p.relay[r] ? p.relay[r]->estimate_count : settings_.roster.size();
    n += (p.relay[r] ? 0 : 1) + (want > have ? want - have : 0);
  }
  for (std::size_t i = 0; i < settings_.roster.size(); ++i) {
    if (waits_for(truth_source(settings_.roster[i]), next_) && !p.truth[i]) ++n;
  }
  return n;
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
