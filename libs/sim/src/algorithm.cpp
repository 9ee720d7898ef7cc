#include "uavrelay/sim/algorithm.hpp"

#include <array>

namespace uavrelay::sim {
namespace {
constexpr std::array<std::pair<Algorithm, std::string_view>, 6> kNames{{
    {Algorithm::kCenterOfMass, "center-of-mass"},
    {Algorithm::kSingleHop, "single-hop"},
    {Algorithm::kNearestPoint, "nearest-point"},
    {Algorithm::kMidpoint, "midpoint"},
    {Algorithm::kHybrid, "hybrid"},
    {Algorithm::kBridge, "bridge"},
}};
}  // namespace

std::string_view to_string(Algorithm a) {
  for (const auto& [alg, name] : kNames) {
    if (alg == a) return name;
  }
  return "unknown";
}

std::optional<Algorithm> parse_algorithm(std::string_view name) {
  for (const auto& [alg, n] : kNames) {
    if (n == name) return alg;
  }
  return std::nullopt;
}

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& entry : kNames) v.emplace_back(entry.second);
    return v;
  }();
  return names;
}

bool scored_single_hop(Algorithm a) { return a == Algorithm::kSingleHop; }

}  // namespace uavrelay::sim
