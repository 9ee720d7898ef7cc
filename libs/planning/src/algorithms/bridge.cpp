// Ours (docs/planner-bridge.md): multi-hop connectivity, then the anticipating minimax
// bridge of the trackers' weakest cut (BridgeObjective).
#include "uavrelay/planning/algorithms.hpp"

using namespace uavrelay::planning;

UAVRELAY_ALGORITHM(bridge) {
  AlgorithmEntry e;
  e.info.name = "bridge";
  e.info.summary = "ours: multi-hop connectivity, then the minimax bridge of the weakest cut, anticipated";
  e.info.order = 50;
  e.info.multi_hop = true;
  e.info.lookahead = true;
  e.make = [](const PlannerSettings&) { return std::make_unique<ObjectivePlanner>(std::make_unique<BridgeObjective>()); };
  return e;
}
