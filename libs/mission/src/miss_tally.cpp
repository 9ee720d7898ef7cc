#include "uavrelay/mission/miss_tally.hpp"

#include <fmt/format.h>

namespace uavrelay::mission {

long MissTally::add(const std::vector<std::uint32_t>& ids) {
  if (ids.empty()) return 0;
  for (auto id : ids) ++by_id_[id];
  return ++steps_;
}

std::string MissTally::describe(std::string_view noun) const {
  std::string out;
  for (const auto& [id, n] : by_id_) {
    if (!out.empty()) out += ", ";
    out += fmt::format("{} {} at {} step{}", noun, id, n, n == 1 ? "" : "s");
  }
  return out;
}

}  // namespace uavrelay::mission
