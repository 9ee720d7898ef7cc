#include "uavrelay/mission/radio_node.hpp"

namespace uavrelay::mission {

void RadioRelayTrack::on_relay_state(std::int64_t step, const Vec2& position_m) {
  relay_at_[step] = position_m;
  while (relay_at_.size() > 64) relay_at_.erase(relay_at_.begin());
}

bool RadioRelayTrack::ready(std::int64_t step) const { return step <= 0 || relay_at_.count(step - 1) != 0; }

std::optional<RadioRelayTrack::Basis> RadioRelayTrack::basis(std::int64_t step) {
  if (step <= 0) return Basis{};
  if (const auto it = relay_at_.find(step - 1); it != relay_at_.end()) return Basis{it->second, false, step - 1};
  if (relay_at_.empty()) return std::nullopt;
  ++stale_steps_;
  return Basis{relay_at_.rbegin()->second, true, relay_at_.rbegin()->first};
}

}  // namespace uavrelay::mission
