#pragma once
// The mission protocol's version, announced by every participant in its discovery
// user data ("run=…;protocol=2;version=0.1.0;…"). Processes of different protocol
// versions cannot fly one mission (a message, topic or rule changed between them), and
// DDS alone may not tell: types of one name match and the mission waits for readiness
// that never comes. So a process that discovers a participant of its own mission
// namespace speaking another version refuses to start, naming both.
//
// Versions: 1, every build before this header (nothing announced); 2, ClockTick's
// run_id and start_utc_ns, RelayState's missed_uav_ids and missed_plans (2026-12-22).
// Bump it with any change to idl/, a topic name or QoS, or a rule of the step protocol.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uavrelay::mission {

inline constexpr int kProtocolVersion = 2;

/// "protocol=<kProtocolVersion>;version=<build_version>", for the participant's user data.
[[nodiscard]] std::string protocol_announcement(std::string_view build_version);
/// The protocol a participant's user data announces; nullopt for none (a build before
/// version 2, or not a uavrelay process).
[[nodiscard]] std::optional<int> announced_protocol(std::string_view user_data);
/// Its build version ("version=…"), or "" when not announced.
[[nodiscard]] std::string announced_build(std::string_view user_data);

struct DiscoveredParticipant {
  std::string name;       ///< participant name ("uavrelay/<ns>/tracker2")
  std::string user_data;  ///< as announced
};
struct ProtocolMismatch {
  std::string peer;        ///< its participant name
  std::string protocol;    ///< "1 (none announced)" or the number
  std::string build;       ///< its build version, "" when not announced
};
/// The first participant of this mission's namespace (`own_prefix`, the participant
/// name of a service without the service: "uavrelay/" or "uavrelay/<ns>/") whose
/// protocol is not `own`; nullopt when every one speaks it. Participants of other
/// namespaces are other missions: not compared.
[[nodiscard]] std::optional<ProtocolMismatch> find_protocol_mismatch(std::string_view own_prefix, int own,
                                                                     const std::vector<DiscoveredParticipant>& peers);

/// Why a process of the mission (`service`, as "tracker2") is not heard, from what
/// discovery shows (uavrelay-ctl status): speaking another protocol; running under
/// another namespace; discovered but its health never arrived (a QoS or security
/// mismatch on the health topic); or not discovered at all (not running, another DDS
/// domain, or, when nothing at all was discovered, multicast blocked).
[[nodiscard]] std::string unmatched_cause(const std::string& service, std::string_view own_prefix, int own,
                                          const std::vector<DiscoveredParticipant>& peers);

}  // namespace uavrelay::mission
