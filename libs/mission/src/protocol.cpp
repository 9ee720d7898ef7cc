#include "uavrelay/mission/protocol.hpp"

#include <fmt/format.h>

#include <charconv>

namespace uavrelay::mission {

namespace {
// The value of `key=` in a ';'-separated user data string; nullopt when absent.
std::optional<std::string_view> field(std::string_view user_data, std::string_view key) {
  std::size_t at = 0;
  while (at <= user_data.size()) {
    const std::size_t end = std::min(user_data.find(';', at), user_data.size());
    const std::string_view item = user_data.substr(at, end - at);
    if (item.size() > key.size() && item.substr(0, key.size()) == key && item[key.size()] == '=') {
      return item.substr(key.size() + 1);
    }
    at = end + 1;
  }
  return std::nullopt;
}
}  // namespace

std::string protocol_announcement(std::string_view build_version) {
  return fmt::format("protocol={};version={}", kProtocolVersion, build_version);
}

std::optional<int> announced_protocol(std::string_view user_data) {
  const auto v = field(user_data, "protocol");
  if (!v) return std::nullopt;
  int n = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), n);
  if (ec != std::errc() || end != v->data() + v->size() || n < 1) return std::nullopt;
  return n;
}

std::string announced_build(std::string_view user_data) { return std::string(field(user_data, "version").value_or("")); }

std::optional<ProtocolMismatch> find_protocol_mismatch(std::string_view own_prefix, int own,
                                                       const std::vector<DiscoveredParticipant>& peers) {
  for (const auto& p : peers) {
    const std::string_view name = p.name;
    if (name.size() <= own_prefix.size() || name.substr(0, own_prefix.size()) != own_prefix) continue;
    if (name.substr(own_prefix.size()).find('/') != std::string_view::npos) continue;  // another namespace
    const auto theirs = announced_protocol(p.user_data);
    if (theirs == own) continue;
    return ProtocolMismatch{p.name, theirs ? std::to_string(*theirs) : std::string("1 (none announced)"), announced_build(p.user_data)};
  }
  return std::nullopt;
}

std::string unmatched_cause(const std::string& service, std::string_view own_prefix, int own,
                            const std::vector<DiscoveredParticipant>& peers) {
  const std::string mine = std::string(own_prefix) + service;
  std::vector<std::string> elsewhere;
  bool any_uavrelay = false;
  for (const auto& p : peers) {
    const std::string_view name = p.name;
    if (name.substr(0, 9) == "uavrelay/") any_uavrelay = true;
    if (p.name == mine) {
      const auto theirs = announced_protocol(p.user_data);
      if (theirs != own) {
        return fmt::format("discovered, but it speaks protocol {} (this command {}): it refuses to fly with this build",
                           theirs ? std::to_string(*theirs) : std::string("1 (none announced)"), own);
      }
      return "discovered, but its health samples did not arrive (a QoS or security mismatch on mission/health, or it is stopping)";
    }
    // "uavrelay/<other ns>/<service>", or "uavrelay/<service>" seen from a namespace
    if (name.substr(0, 9) == "uavrelay/") {
      const std::string_view rest = name.substr(9);
      const std::string suffix = "/" + service;
      if (rest == service) {
        elsewhere.emplace_back("no namespace");
      } else if (rest.size() > suffix.size() && rest.substr(rest.size() - suffix.size()) == suffix) {
        elsewhere.push_back(fmt::format("namespace '{}'", rest.substr(0, rest.size() - suffix.size())));
      }
    }
  }
  if (!elsewhere.empty()) return fmt::format("not in this mission's namespace: a {} runs with {}", service, elsewhere.front());
  if (!any_uavrelay) {
    return "nothing of uavrelay discovered on this domain: not running, another DDS domain, or discovery blocked (no multicast "
           "on this network: --peer or --discovery-server)";
  }
  return "not discovered: not running, or on another DDS domain";
}

}  // namespace uavrelay::mission
