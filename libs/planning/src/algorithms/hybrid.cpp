// Hybrid (paper Sec. V-B, paper-notes §8): single-hop while its optimum is positive,
// else midpoint (plan_hybrid).
#include "uavrelay/planning/algorithms.hpp"

using namespace uavrelay::planning;

namespace {
class HybridPlanner final : public RelayPlanner {
 public:
  PlanResult plan(const uavrelay::mobility::RelayState& start, const HorizonPrediction& prediction,
                  const PlannerSettings& settings) override {
    return plan_hybrid(start, prediction, settings);
  }
};
}  // namespace

UAVRELAY_ALGORITHM(hybrid) {
  AlgorithmEntry e;
  e.info.name = "hybrid";
  e.info.summary = "single-hop while its optimum is positive, else midpoint";
  e.info.order = 40;
  e.info.paper = true;
  e.info.multi_hop = true;
  e.make = [](const PlannerSettings&) { return std::make_unique<HybridPlanner>(); };
  return e;
}
