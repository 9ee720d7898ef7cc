#include "uavrelay/mission/roles.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>

namespace uavrelay::mission {
namespace {

// Start-up waits (secure missions): tracker < relay < recorder and radio < clock, each
// long enough for the one before it to rejoin once.
constexpr std::array<RoleSpec, 6> kRoles{{
    {Role::kClock, "clock", "uavrelay-clock", false, true, 24.0},
    {Role::kRecorder, "recorder", "uavrelay-recorder", false, true, 18.0},
    {Role::kRadio, "radio", "uavrelay-radio", false, true, 18.0},
    {Role::kRelay, "relay", "uavrelay-relay", true, false, 14.0},
    {Role::kTracker, "tracker", "uavrelay-tracker", true, false, 10.0},
    {Role::kView, "view", "uavrelay-view", false, false, 0.0},
}};

bool digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
}

}  // namespace

const RoleSpec& role_spec(Role role) {
  return *std::find_if(kRoles.begin(), kRoles.end(), [&](const RoleSpec& r) { return r.role == role; });
}

std::optional<Role> role_of(std::string_view process_name) {
  for (const RoleSpec& r : kRoles) {
    if (process_name == r.name && r.role != Role::kTracker) return r.role;  // (a tracker always has its id)
    // Numbered: tracker<id>, relay<k>.
    const bool numbered = r.role == Role::kTracker || r.role == Role::kRelay;
    if (numbered && process_name.substr(0, r.name.size()) == r.name && digits(process_name.substr(r.name.size()))) return r.role;
  }
  return std::nullopt;
}

}  // namespace uavrelay::mission
