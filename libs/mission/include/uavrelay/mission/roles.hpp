#pragma once
// The mission's roles, declared once: each process's name on the mission's topics and
// in its participant, what it is (a UAV, restarted on failure and lost without ending
// the mission, or infrastructure, whose loss ends it), its executable, and how long a
// secure start-up waits for its endpoints before it rejoins (the clock waits longest:
// it is the other side's to fix first). The launcher, the clock's barrier, the
// start-up watch and uavrelay-ctl read this table instead of spelling names.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace uavrelay::mission {

enum class Role { kClock, kRecorder, kRadio, kRelay, kTracker, kView };

struct RoleSpec {
  Role role;
  std::string_view name;     ///< the process's name; trackers and relays of K > 1 add a number
  std::string_view binary;   ///< its executable
  bool uav;                  ///< a UAV process: restarted on failure; its status 3 folds into the mission's
  bool infrastructure;       ///< its loss ends the mission (aborts), its status is the mission's
  double rejoin_after_s;     ///< secure start-up: rejoin when unmatched this long (mission::StartupWatch); 0: none
};

/// The row of `role`.
[[nodiscard]] const RoleSpec& role_spec(Role role);
/// The role of a process name: "clock", "recorder", "radio", "view", "relay", "relay2",
/// "tracker7"; nothing for another name.
[[nodiscard]] std::optional<Role> role_of(std::string_view process_name);

}  // namespace uavrelay::mission
