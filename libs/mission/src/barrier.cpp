#include "uavrelay/mission/barrier.hpp"

#include <algorithm>

namespace uavrelay::mission {

StepBarrier::StepBarrier(BarrierSettings settings) : settings_(std::move(settings)) {
  settings_.window = std::max(1, settings_.window);
}

void StepBarrier::on_done(const std::string& name, std::int64_t step) {
  if (std::find(settings_.participants.begin(), settings_.participants.end(), name) == settings_.participants.end()) {
    return;  // not one of ours (a tool listening, another mission's name)
  }
  auto [it, fresh] = done_.emplace(name, step);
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
  while (ticked_at_s_.size() > static_cast<std::size_t>(settings_.window)) ticked_at_s_.erase(ticked_at_s_.begin());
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
  const auto at = ticked_at_s_.find(need);
  const double since_s = at == ticked_at_s_.end() ? 0.0 : at->second;
  if (now_s - since_s < settings_.lost_after_s) return BarrierState::kWaiting;
  const double infrastructure_s = std::max(settings_.lost_after_s, settings_.infrastructure_lost_after_s);
  bool abort = false, wait_for_infrastructure = false;
  for (const auto& p : settings_.participants) {
    if (lost_.count(p) || last_done(p) >= need) continue;
    if (settings_.infrastructure.count(p) > 0 && now_s - since_s < infrastructure_s) {
      wait_for_infrastructure = true;  // the rest may be lost by now; this one is waited for
      continue;
    }
    lost_.insert(p);
    ever_lost_.insert(p);
    events_.push_back({BarrierEvent::Kind::kLost, p, need});
    abort = abort || settings_.infrastructure.count(p) > 0;
  }
  if (abort) return BarrierState::kAbort;
  return wait_for_infrastructure ? BarrierState::kWaiting : BarrierState::kAdvance;
}

std::vector<BarrierEvent> StepBarrier::take_events() {
  std::vector<BarrierEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace uavrelay::mission
