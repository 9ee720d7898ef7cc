#include "uavrelay/mission/startup_watch.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

namespace uavrelay::mission {

std::size_t StartupWatch::add(std::string name, int expected) {
  entries_.push_back({std::move(name), expected, std::nullopt});
  return entries_.size() - 1;
}

std::optional<std::string> StartupWatch::poll(double now_s, const std::vector<int>& matched) {
  if (matched.size() != entries_.size()) throw std::invalid_argument("StartupWatch::poll: one count per endpoint");
  std::optional<std::string> why;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (matched[i] >= e.expected) {
      e.matched_at_s = now_s;
      continue;
    }
    const double since_s = e.matched_at_s.value_or(start_s_);
    if (!why && now_s - since_s >= settings_.rejoin_after_s) {
      why = fmt::format("{}: {} of {} peers matched for {:.0f} s", e.name, matched[i], e.expected, now_s - since_s);
    }
  }
  return why;
}

}  // namespace uavrelay::mission
