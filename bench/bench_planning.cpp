// One planning step of the relay: N = 3 trackers at the paper's scale, F = 1 and 4.
#include <benchmark/benchmark.h>

#include <memory>

#include "uavrelay/planning/planner.hpp"

using namespace uavrelay;
using namespace uavrelay::planning;

namespace {
HorizonPrediction paper_like(int horizon) {
  // Trackers spread so the relay sits near the range limit of some links.
  HorizonPrediction p;
  const Vec2 c[3] = {Vec2(0, 0), Vec2(60000, 40000), Vec2(-30000, 120000)};
  const Vec2 v[3] = {Vec2(25, 25), Vec2(30, 0), Vec2(0, -25)};
  for (int t = 1; t <= horizon; ++t) {
    std::vector<Vec2> ct;
    std::vector<double> rt;
    for (int i = 0; i < 3; ++i) {
      ct.push_back(c[i] + 2.0 * t * v[i]);
      rt.push_back(10.0 * v[i].norm());
    }
    p.centers_m.push_back(ct);
    p.radii_m.push_back(rt);
  }
  return p;
}

void run(benchmark::State& state, Objective& obj) {
  const auto pred = paper_like(static_cast<int>(state.range(0)));
  PlannerSettings s;
  s.range_m = 100000.0;
  mobility::RelayState start;
  start.position_m = Vec2(10000, 60000);
  for (auto _ : state) benchmark::DoNotOptimize(plan(start, obj, pred, s).objective_value);
}
}  // namespace

static void BM_PlanSingleHop(benchmark::State& state) {
  SingleHopObjective obj;
  run(state, obj);
}
static void BM_PlanNearestPoint(benchmark::State& state) {
  MultiHopObjective obj(MultiHopTerminal::kNearestPoint);
  run(state, obj);
}
static void BM_PlanMidpoint(benchmark::State& state) {
  MultiHopObjective obj(MultiHopTerminal::kMidpoint);
  run(state, obj);
}
static void BM_PlanHybrid(benchmark::State& state) {
  const auto pred = paper_like(static_cast<int>(state.range(0)));
  PlannerSettings s;
  s.range_m = 100000.0;
  mobility::RelayState start;
  start.position_m = Vec2(10000, 60000);
  bool single = false;
  for (auto _ : state) benchmark::DoNotOptimize(plan_hybrid(start, pred, s, single).objective_value);
}
BENCHMARK(BM_PlanSingleHop)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanNearestPoint)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanMidpoint)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanHybrid)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);
