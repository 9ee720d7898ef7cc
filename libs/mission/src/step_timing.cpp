#include "uavrelay/mission/step_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavrelay::mission {

namespace {
constexpr double kMinSeconds = 1e-6;
constexpr double kRatio = 1.05;
}  // namespace

void DurationHistogram::add(double seconds) {
  if (!(seconds >= 0.0)) return;  // NaN or negative (clock skew between two wall reads): not a duration
  const double x = std::max(seconds, kMinSeconds);
  const int bin = std::clamp(static_cast<int>(std::log(x / kMinSeconds) / std::log(kRatio)), 0, kBins - 1);
  ++bins_[static_cast<std::size_t>(bin)];
  ++count_;
  sum_ += seconds;
}

double DurationHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::size_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= std::max<std::size_t>(rank, 1)) return kMinSeconds * std::pow(kRatio, b + 0.5);
  }
  return kMinSeconds * std::pow(kRatio, kBins);
}

std::string participant_kind(const std::string& name) {
  if (name.rfind("tracker", 0) == 0) return "trackers";
  if (name.rfind("relay", 0) == 0) return "relays";
  return name;
}

void StepTiming::ticked(std::int64_t step, double t_s) {
  if (last_tick_s_ >= 0.0) interval_.add(t_s - last_tick_s_);
  last_tick_s_ = t_s;
  open_[step].tick_s = t_s;
  settle(step - static_cast<std::int64_t>(settle_steps_));
}

void StepTiming::reported(const std::string& participant, std::int64_t step, double t_s) {
  const auto it = open_.find(step);
  if (it == open_.end()) return;  // readiness (-1), or a step already counted
  double& last = it->second.last_report_s[participant_kind(participant)];
  last = std::max(last, t_s);
}

void StepTiming::settle(std::int64_t before) {
  while (!open_.empty() && open_.begin()->first < before) {
    const Open& o = open_.begin()->second;
    for (const auto& [kind, t] : o.last_report_s) to_report_[kind].add(t - o.tick_s);
    open_.erase(open_.begin());
  }
}

void StepTiming::finish() { settle(std::numeric_limits<std::int64_t>::max()); }

std::vector<StepTiming::Stage> StepTiming::summary() const {
  std::vector<Stage> out;
  const auto stage = [](const std::string& kind, const DurationHistogram& h) {
    return Stage{kind, h.count(), 1e3 * h.quantile(0.5), 1e3 * h.quantile(0.9), 1e3 * h.quantile(0.99), 1e3 * h.mean()};
  };
  for (const char* kind : {"trackers", "relays", "recorder", "radio"}) {
    if (const auto it = to_report_.find(kind); it != to_report_.end()) out.push_back(stage(kind, it->second));
  }
  out.push_back(stage("tick interval", interval_));
  return out;
}

}  // namespace uavrelay::mission
