#include <catch2/catch.hpp>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/mission/timings.hpp"

using uavrelay::mission::ProtocolTimings;

TEST_CASE("protocol timings: the waits keep their order for every lease and mode a mission may set", "[mission]") {
  namespace limits = uavrelay::config::limits;
  // Every lease the loader accepts, both modes, real-time periods from 1 ms to an hour.
  for (double lease : {limits::kMinLeaseS, 0.5, 2.0, 30.0, limits::kMaxLeaseS}) {
    for (bool lockstep : {true, false}) {
      for (double period : {0.001, 0.2, 2.0, 3600.0}) {
        const ProtocolTimings t = ProtocolTimings::from_lease(lease, lockstep, period);
        INFO("lease " << lease << " lockstep " << lockstep << " period " << period);
        REQUIRE(t.check() == nullptr);
        REQUIRE(t.lease_s == lease);
      }
    }
  }
  // The multiples, as the services used them before they were declared here.
  const ProtocolTimings l = ProtocolTimings::from_lease(2.0, true, 0.0);
  REQUIRE(l.relay_waits_for_tracker_s == 2.0);
  REQUIRE(l.recorder_waits_for_relay_s == 4.0);
  REQUIRE(l.clock_declares_lost_s == 6.0);
  REQUIRE(l.clock_declares_infrastructure_lost_s == 12.0);
  REQUIRE(l.relay_waits_for_radio_s == 14.0);
  REQUIRE(l.radio_waits_for_relay_s == 6.0);
  REQUIRE(l.recorder_waits_for_last_plan_s == 2.0);
  REQUIRE(l.follower_declares_clock_lost_s == 13.0);
  // Real time: the relay waits at most a quarter step, the recorder a lease more.
  const ProtocolTimings r = ProtocolTimings::from_lease(2.0, false, 0.2);
  REQUIRE(r.relay_waits_for_tracker_s == 0.05);
  REQUIRE(r.recorder_waits_for_relay_s == 2.05);
  // check() names what breaks the order.
  ProtocolTimings bad = l;
  bad.relay_waits_for_radio_s = bad.clock_declares_infrastructure_lost_s;
  REQUIRE(std::string(bad.check()) == "the relay gives up on the radio before the clock does");
  bad = l;
  bad.recorder_waits_for_relay_s = l.clock_declares_lost_s;
  REQUIRE(std::string(bad.check()) == "the clock declares a UAV lost while the recorder still waits");
}
