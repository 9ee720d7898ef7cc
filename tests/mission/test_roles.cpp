#include <catch2/catch.hpp>

#include "uavrelay/mission/roles.hpp"

using uavrelay::mission::Role;
using uavrelay::mission::role_of;
using uavrelay::mission::role_spec;

TEST_CASE("roles: process names map to their role, and the table's kinds and start-up waits are the protocol's", "[mission]") {
  REQUIRE(role_of("clock") == Role::kClock);
  REQUIRE(role_of("recorder") == Role::kRecorder);
  REQUIRE(role_of("radio") == Role::kRadio);
  REQUIRE(role_of("view") == Role::kView);
  REQUIRE(role_of("relay") == Role::kRelay);
  REQUIRE(role_of("relay2") == Role::kRelay);
  REQUIRE(role_of("tracker17") == Role::kTracker);
  // Not a role: a bare "tracker", a suffix that is not a number, a ctl client, another prefix.
  REQUIRE_FALSE(role_of("tracker"));
  REQUIRE_FALSE(role_of("tracker1x"));
  REQUIRE_FALSE(role_of("relayx"));
  REQUIRE_FALSE(role_of("ctl-123"));
  REQUIRE_FALSE(role_of("clock2"));
  REQUIRE_FALSE(role_of(""));
  // UAVs are restarted and lost without ending the mission; infrastructure ends it.
  for (Role r : {Role::kRelay, Role::kTracker}) REQUIRE((role_spec(r).uav && !role_spec(r).infrastructure));
  for (Role r : {Role::kClock, Role::kRecorder, Role::kRadio}) REQUIRE((!role_spec(r).uav && role_spec(r).infrastructure));
  REQUIRE((!role_spec(Role::kView).uav && !role_spec(Role::kView).infrastructure));
  // Secure start-up: each waits longer than the one it depends on may need to rejoin.
  REQUIRE(role_spec(Role::kTracker).rejoin_after_s < role_spec(Role::kRelay).rejoin_after_s);
  REQUIRE(role_spec(Role::kRelay).rejoin_after_s < role_spec(Role::kRecorder).rejoin_after_s);
  REQUIRE(role_spec(Role::kRecorder).rejoin_after_s == role_spec(Role::kRadio).rejoin_after_s);
  REQUIRE(role_spec(Role::kRecorder).rejoin_after_s < role_spec(Role::kClock).rejoin_after_s);
  REQUIRE(role_spec(Role::kTracker).binary == "uavrelay-tracker");
}
