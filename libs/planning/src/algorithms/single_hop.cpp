// Single-hop (paper Sec. V-A, eq. 23-25): every tracker linked to the relay directly.
#include "uavrelay/planning/algorithms.hpp"

using namespace uavrelay::planning;

UAVRELAY_ALGORITHM(single_hop) {
  AlgorithmEntry e;
  e.info.name = "single-hop";
  e.info.summary = "eq. 25: maximise the probability that every tracker links to the relay directly";
  e.info.order = 10;
  e.info.paper = true;
  e.info.scored_single_hop = true;
  e.make = [](const PlannerSettings& s) {
    return std::make_unique<ObjectivePlanner>(
        std::make_unique<SingleHopObjective>(kDefaultEpsilonPerM, s.single_hop_aggregation), true);
  };
  return e;
}
