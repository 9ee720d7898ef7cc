#include "uavrelay/mission/timings.hpp"

#include <algorithm>

namespace uavrelay::mission {

ProtocolTimings ProtocolTimings::from_lease(double lease_s, bool lockstep, double period_s) {
  ProtocolTimings t;
  t.lease_s = lease_s;
  t.relay_waits_for_tracker_s = lockstep ? lease_s : std::min(lease_s, 0.25 * period_s);
  // Real time: a lease more than the relay's wait (nobody waits for the recorder there,
  // so a longer wait costs only recording latency).
  t.recorder_waits_for_relay_s = lockstep ? 2.0 * lease_s : t.relay_waits_for_tracker_s + lease_s;
  t.clock_declares_lost_s = 3.0 * lease_s;
  t.clock_declares_infrastructure_lost_s = 6.0 * lease_s;
  t.relay_waits_for_radio_s = 7.0 * lease_s;
  t.radio_waits_for_relay_s = 3.0 * lease_s;
  t.recorder_waits_for_last_plan_s = lease_s;
  t.follower_declares_clock_lost_s = 4.0 * lease_s + 5.0;
  return t;
}

const char* ProtocolTimings::check() const {
  if (!(relay_waits_for_tracker_s <= lease_s)) return "the relay waits longer than a lease for a tracker";
  if (!(relay_waits_for_tracker_s < recorder_waits_for_relay_s)) return "the recorder gives up on the relay before the relay on a tracker";
  if (!(recorder_waits_for_relay_s < clock_declares_lost_s)) return "the clock declares a UAV lost while the recorder still waits";
  if (!(clock_declares_lost_s < clock_declares_infrastructure_lost_s)) return "infrastructure is lost before a UAV would be";
  if (!(clock_declares_infrastructure_lost_s < relay_waits_for_radio_s)) return "the relay gives up on the radio before the clock does";
  if (!(radio_waits_for_relay_s < clock_declares_infrastructure_lost_s)) return "the clock gives up on the radio while it waits for a relay";
  if (!(follower_declares_clock_lost_s > lease_s)) return "a follower declares the clock gone within one lease";
  return nullptr;
}

}  // namespace uavrelay::mission
