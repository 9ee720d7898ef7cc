#include "uavrelay/mission/history.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace uavrelay::mission {

std::size_t step_reporters(const FleetShape& fleet) { return fleet.relays + 1 + fleet.trackers + (fleet.radio ? 1 : 0); }

SharedHistories shared_histories(const FleetShape& fleet) {
  const std::size_t steps = static_cast<std::size_t>(std::max(1, fleet.window)) + 1;
  const auto depth = [](std::size_t n) { return static_cast<int>(std::min<std::size_t>(n, 1U << 30)); };
  SharedHistories h;
  h.step_done = depth(step_reporters(fleet) * steps);
  h.relay_estimates = depth(std::max<std::size_t>(1, fleet.trackers) * steps);
  h.health = depth(2 * (step_reporters(fleet) + 2));  // + the clock and a ground station
  return h;
}

int udp_receive_buffer_bytes(const FleetShape& fleet) {
  if (fleet.trackers <= 16) return 0;
  return static_cast<int>(std::min<std::size_t>((step_reporters(fleet) + 1) * 32 * 1024, 64U << 20));
}

std::optional<std::string> check_shared_histories(const FleetShape& fleet) {
  const SharedHistories h = shared_histories(fleet);
  const std::size_t steps = static_cast<std::size_t>(std::max(1, fleet.window)) + 1;
  if (h.step_done > kMaxSharedHistory) {
    return fmt::format("{} processes report each step and {} steps can be in flight (lockstep window {} + 1): "
                       "the step reports need a history of {} samples, more than {}",
                       step_reporters(fleet), steps, fleet.window, h.step_done, kMaxSharedHistory);
  }
  if (h.relay_estimates > kMaxSharedHistory) {
    return fmt::format("{} trackers and {} steps in flight (lockstep window {} + 1): a relay's estimates need a "
                       "history of {} samples, more than {}",
                       fleet.trackers, steps, fleet.window, h.relay_estimates, kMaxSharedHistory);
  }
  return std::nullopt;
}

}  // namespace uavrelay::mission
