#include "uavrelay/mission/startup_watch.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

namespace uavrelay::mission {

std::size_t StartupWatch::add(std::string name, int expected, bool probed) {
  Entry e;
  e.name = std::move(name);
  e.expected = expected;
  e.probed = probed;
  entries_.push_back(std::move(e));
  return entries_.size() - 1;
}

StartupVerdict StartupWatch::poll(double now_s, const std::vector<EndpointState>& now) {
  if (now.size() != entries_.size()) throw std::invalid_argument("StartupWatch::poll: one state per endpoint");
  StartupVerdict v;
  v.settled = true;
  const auto rejoin = [&](std::string why) {
    if (!v.rejoin) v.rejoin = std::move(why);
  };
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    const EndpointState& s = now[i];
    const bool more_readers = s.matched > e.last_matched;
    e.last_matched = s.matched;
    if (s.matched < e.expected) {
      v.settled = false;
      const double since_s = e.matched_at_s.value_or(start_s_);
      if (now_s - since_s >= settings_.rejoin_after_s) {
        rejoin(fmt::format("{}: {} of {} peers matched for {:.0f} s", e.name, s.matched, e.expected, now_s - since_s));
      }
      continue;
    }
    e.matched_at_s = now_s;
    if (!e.probed || s.matched == 0) continue;
    // A reader that matched after the newest probe never saw it (VOLATILE, or it
    // arrived after the history it reads): probe again for it.
    if (!e.probe_at_s || more_readers) {
      e.probe_at_s = now_s;
      e.probe_acked = false;
      v.probe.push_back(i);
      v.settled = false;
      continue;
    }
    if (s.acked) e.probe_acked = true;
    if (e.probe_acked) continue;
    v.settled = false;
    if (now_s - *e.probe_at_s >= settings_.probe_acked_within_s) {
      rejoin(fmt::format("{}: start probe not acknowledged by its {} matched reader{} for {:.0f} s", e.name, s.matched,
                         s.matched == 1 ? "" : "s", now_s - *e.probe_at_s));
    }
  }
  return v;
}

}  // namespace uavrelay::mission
