#pragma once
// Every wait of the mission protocol, as multiples of one liveliness lease
// (mission.lease_s), declared once. The services read them from here; the order
// between them is the protocol's contract (checked by ProtocolTimings::check and by
// tests/mission/test_timings.cpp):
//
//   relay waits for a tracker's sample      1 lease  (lockstep; real time: at most a quarter step)
//   < recorder waits for the relay's state  2 leases (lockstep: the relay may itself wait one;
//                                                     real time: the relay's wait and a lease)
//   < clock declares a UAV lost             3 leases (the chain tracker -> relay -> recorder fits)
//   < clock declares infrastructure lost    6 leases (recorder, radio: losing one aborts; a
//                                                     restarting relay keeps the recorder waiting)
//   < relay waits for the radio's decision  7 leases (the clock gives up on a silent radio first)
//
//   radio waits for a silent relay          3 leases < clock declares infrastructure lost
//   recorder waits for the last plan        1 lease  (after the last step; nobody waits for it)
//   a follower declares the clock gone      4 leases + 5 s without its liveliness (not its ticks:
//                                                     a clock waiting for a slow peer stays alive)
namespace uavrelay::mission {

struct ProtocolTimings {
  double lease_s = 2.0;
  double relay_waits_for_tracker_s = 2.0;
  double recorder_waits_for_relay_s = 4.0;
  double clock_declares_lost_s = 6.0;
  double clock_declares_infrastructure_lost_s = 12.0;
  double relay_waits_for_radio_s = 14.0;
  double radio_waits_for_relay_s = 6.0;
  double recorder_waits_for_last_plan_s = 2.0;
  double follower_declares_clock_lost_s = 13.0;

  /// The waits of a mission with this lease. `lockstep`: the mode; `period_s`: real
  /// time's wall seconds per step (the relay's tracker wait is capped at a quarter of
  /// it, and the recorder waits one lease: nobody waits for it there).
  [[nodiscard]] static ProtocolTimings from_lease(double lease_s, bool lockstep, double period_s);
  /// The order above, or what breaks it (nullptr when it holds).
  [[nodiscard]] const char* check() const;
};

}  // namespace uavrelay::mission
