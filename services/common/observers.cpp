// Declared observers: who they are (discovery), their presence at the start and their
// acknowledgements at each step (observers.hpp).
#include "observers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace uavrelay::services {

Observers::Observers(const transport::Participant& p, const Mission& m)
    : p_(p), declared_(m.config.observers), wanted_(m.lockstep() ? m.config.observers : 0), lease_s_(m.config.lease_s) {
  for (const auto& name : step_reporter_names(m)) mission_.insert(m.topics.participant(name));
  mission_.insert(m.topics.participant(std::string(mission::role_spec(Role::kClock).name)));
  if (m.config.observers > 0 && !m.lockstep()) {
    spdlog::warn("mission.observers: {} declared, but a real-time mission waits for nobody (the wall clock paces it)", m.config.observers);
  }
}

std::vector<std::string> Observers::outside(const std::string& topic) const {
  std::vector<std::string> out;
  for (const auto& r : p_.readers_of(topic)) {
    if (!r.reliable || r.participant.empty() || mission_.count(r.participant) > 0) continue;
    // uavrelay-ctl (ctl-<pid>) reads health for a status: a ground station's glance, not an observer.
    const auto slash = r.participant.rfind('/');
    if (r.participant.compare(slash == std::string::npos ? 0 : slash + 1, 4, "ctl-") == 0) continue;
    out.push_back(r.participant);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool Observers::present() {
  if (!on()) return true;
  for (const auto& topic : topics_) {
    const auto readers = outside(topic);
    if (static_cast<int>(readers.size()) >= wanted_) continue;
    if (said_short_ != topic) {
      said_short_ = topic;
      spdlog::info("waiting for {} observer{} of {} (mission.observers; {} there now{}{})", wanted_, wanted_ == 1 ? "" : "s", topic,
                   readers.size(), readers.empty() ? "" : ": ", fmt::join(readers, ", "));
    }
    return false;
  }
  return true;
}

bool Observers::wait_acked(std::int64_t step) {
  if (!on()) return true;
  const auto slice = std::chrono::milliseconds(100);
  double waited_s = 0.0;
  for (std::size_t i = 0; i < acked_.size(); ++i) {
    while (!acked_[i](slice)) {
      if (stop_requested().load()) return false;
      waited_s += 0.1;
      if (waited_s >= lease_s_ && waited_s - 0.1 < lease_s_) {
        spdlog::warn("step {}: a reader of {} has not acknowledged it for {:g} s (an observer behind: the mission waits for it)", step,
                     topics_[i], lease_s_);
      }
    }
  }
  return true;
}

void Observers::say_undeclared() const {
  if (declared_ > 0) return;
  std::map<std::string, std::vector<std::string>> topics_of;  // reader's participant -> the topics it read
  for (const auto& topic : topics_) {
    for (const auto& reader : outside(topic)) topics_of[reader].push_back(topic);
  }
  for (auto& [reader, topics] : topics_of) {
    std::sort(topics.begin(), topics.end());
    spdlog::warn("{} read {} outside the mission, not declared (mission.observers: 0): a reliable reader more than a writer's "
                 "history behind loses samples, which Fast DDS 2.9 does not count; declare it to have the mission wait for it",
                 reader, fmt::join(topics, ", "));
  }
}

}  // namespace uavrelay::services
