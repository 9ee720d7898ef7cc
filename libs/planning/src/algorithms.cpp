#include "uavrelay/planning/algorithms.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace uavrelay::planning {

// Defined by the build (registered_algorithms.cpp, one call per file of src/algorithms).
std::vector<AlgorithmEntry> registered_algorithms();

const std::vector<AlgorithmEntry>& algorithms() {
  static const std::vector<AlgorithmEntry> all = [] {
    std::vector<AlgorithmEntry> v = registered_algorithms();
    std::sort(v.begin(), v.end(), [](const AlgorithmEntry& a, const AlgorithmEntry& b) {
      return a.info.order != b.info.order ? a.info.order < b.info.order : a.info.name < b.info.name;
    });
    for (std::size_t i = 0; i < v.size(); ++i) {
      const AlgorithmInfo& a = v[i].info;
      if (a.name.empty()) throw std::logic_error("a registered algorithm has no name");
      if (a.centroid == static_cast<bool>(v[i].make)) {
        throw std::logic_error("algorithm " + std::string(a.name) + ": a planner exactly when it is not a centroid rule");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (v[j].info.name == a.name) throw std::logic_error("algorithm " + std::string(a.name) + " registered twice");
      }
    }
    return v;
  }();
  return all;
}

const AlgorithmEntry* find_algorithm(std::string_view name) {
  for (const auto& e : algorithms()) {
    if (e.info.name == name) return &e;
  }
  return nullptr;
}

}  // namespace uavrelay::planning
