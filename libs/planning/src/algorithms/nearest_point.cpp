// Nearest point (paper Sec. V-B, eq. 30): multi-hop, Mayer term towards the tracker
// furthest from the others.
#include "uavrelay/planning/algorithms.hpp"

using namespace uavrelay::planning;

UAVRELAY_ALGORITHM(nearest_point) {
  AlgorithmEntry e;
  e.info.name = "nearest-point";
  e.info.summary = "eq. 30: multi-hop connectivity, then the point nearest the most isolated tracker";
  e.info.order = 20;
  e.info.paper = true;
  e.info.multi_hop = true;
  e.make = [](const PlannerSettings& s) {  // the authors' greedy search: their distance term at every step
    return std::make_unique<ObjectivePlanner>(
        std::make_unique<MultiHopObjective>(MultiHopTerminal::kNearestPoint, kDefaultEpsilonPerM, s.method == SearchMethod::kGreedySpeed));
  };
  return e;
}
