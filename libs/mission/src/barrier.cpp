#include "uavrelay/mission/barrier.hpp"

#include <algorithm>

namespace uavrelay::mission {

StepBarrier::StepBarrier(BarrierSettings settings) : settings_(std::move(settings)) {
  settings_.window = std::max(1, settings_.window);
}

void StepBarrier::on_done(const std::string& name, std::int64_t step, double now_s) {
  if (std::find(settings_.participants.begin(), settings_.participants.end(), name) == settings_.participants.end()) {
    return;  // not one of ours (a tool listening, another mission's name)
  }
  auto [it, fresh] = done_.emplace(name, step);
  if (fresh || step > it->second) progressed_at_s_[name] = now_s;
  if (!fresh) it->second = std::max(it->second, step);
  if (lost_.erase(name) > 0) events_.push_back({BarrierEvent::Kind::kBack, name, step});
}

std::vector<std::string> StepBarrier::not_ready() const {
  std::vector<std::string> out;
  for (const auto& p : settings_.participants)
    if (!done_.count(p)) out.push_back(p);
  std::sort(out.begin(), out.end());
  return out;
}

void StepBarrier::ticked(std::int64_t step, double now_s) {
  step_ = step;
  ticked_at_s_[step] = now_s;
  // Kept: the ticks since the oldest one a live participant has not reported yet (when
  // it fell behind, in real time many steps ago) and the window's.
  std::int64_t keep_from = need();
  for (const auto& p : settings_.participants) {
    if (lost_.count(p) == 0) keep_from = std::min(keep_from, last_done(p) + 1);
  }
  ticked_at_s_.erase(ticked_at_s_.begin(), ticked_at_s_.lower_bound(keep_from));
}

double StepBarrier::behind_since_s(const std::string& name) const {
  const auto it = ticked_at_s_.find(last_done(name) + 1);  // the first tick it did not report
  const double tick_s = it != ticked_at_s_.end() ? it->second : (ticked_at_s_.empty() ? 0.0 : ticked_at_s_.begin()->second);
  const auto p = progressed_at_s_.find(name);
  return p == progressed_at_s_.end() ? tick_s : std::max(tick_s, p->second);
}

std::int64_t StepBarrier::last_done(const std::string& name) const {
  const auto it = done_.find(name);
  return it == done_.end() ? -2 : it->second;
}

std::size_t StepBarrier::awaiting() const {
  return static_cast<std::size_t>(std::count_if(settings_.participants.begin(), settings_.participants.end(), [&](const std::string& p) {
    return lost_.count(p) == 0 && last_done(p) < need();
  }));
}

bool StepBarrier::all_done(std::int64_t step) const {
  return std::all_of(settings_.participants.begin(), settings_.participants.end(),
                     [&](const std::string& p) { return lost_.count(p) > 0 || last_done(p) >= step; });
}

BarrierState StepBarrier::poll(double now_s) {
  const std::int64_t need = this->need();
  if (need < 0 || all_done(need)) return BarrierState::kAdvance;
  const double infrastructure_s = std::max(settings_.lost_after_s, settings_.infrastructure_lost_after_s);
  bool abort = false, waiting = false;
  for (const auto& p : settings_.participants) {
    if (lost_.count(p) || last_done(p) >= need) continue;
    // Silent since the first tick it did not report: in lockstep the tick it holds up;
    // in real time, where ticks go on, maybe many ticks ago.
    const bool infrastructure = settings_.infrastructure.count(p) > 0;
    if (now_s - behind_since_s(p) < (infrastructure ? infrastructure_s : settings_.lost_after_s)) {
      waiting = true;  // (infrastructure is waited for longer: the rest may be lost by now)
      continue;
    }
    lost_.insert(p);
    ever_lost_.insert(p);
    events_.push_back({BarrierEvent::Kind::kLost, p, last_done(p) + 1});
    abort = abort || infrastructure;
  }
  if (abort) return BarrierState::kAbort;
  return waiting ? BarrierState::kWaiting : BarrierState::kAdvance;
}

std::vector<BarrierEvent> StepBarrier::take_events() {
  std::vector<BarrierEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace uavrelay::mission
