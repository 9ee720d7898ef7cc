// Midpoint (paper Sec. V-B, eq. 34): multi-hop, Mayer term towards the midpoint of the
// most isolated tracker and the others.
#include "uavrelay/planning/algorithms.hpp"

using namespace uavrelay::planning;

UAVRELAY_ALGORITHM(midpoint) {
  AlgorithmEntry e;
  e.info.name = "midpoint";
  e.info.summary = "eq. 34: multi-hop connectivity, then the midpoint between the most isolated tracker and the rest";
  e.info.order = 30;
  e.info.paper = true;
  e.info.multi_hop = true;
  e.make = [](const PlannerSettings& s) {  // the authors' greedy search: their distance term at every step
    return std::make_unique<ObjectivePlanner>(
        std::make_unique<MultiHopObjective>(MultiHopTerminal::kMidpoint, kDefaultEpsilonPerM, s.method == SearchMethod::kGreedySpeed));
  };
  return e;
}
