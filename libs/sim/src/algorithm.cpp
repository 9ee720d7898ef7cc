#include "uavrelay/sim/algorithm.hpp"

#include <stdexcept>

namespace uavrelay::sim {

const planning::AlgorithmEntry& Algorithm::entry() const {
  const planning::AlgorithmEntry* e = planning::find_algorithm(name_);
  if (e == nullptr) throw std::logic_error("algorithm " + std::string(name_) + " is not registered");
  return *e;
}

std::optional<Algorithm> parse_algorithm(std::string_view name) {
  const planning::AlgorithmEntry* e = planning::find_algorithm(name);
  if (e == nullptr) return std::nullopt;
  return Algorithm(e->info.name);
}

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& e : planning::algorithms()) v.emplace_back(e.info.name);
    return v;
  }();
  return names;
}

std::vector<Algorithm> paper_algorithms() {
  std::vector<Algorithm> v;
  for (const auto& e : planning::algorithms()) {
    if (e.info.paper) v.push_back(*parse_algorithm(e.info.name));
  }
  return v;
}

}  // namespace uavrelay::sim
