// One planning step of the relay: N = 3 trackers at the paper's scale, F = 1 and 4.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/planning/planner.hpp"
#include "uavrelay/sim/run.hpp"

using namespace uavrelay;
using namespace uavrelay::planning;

namespace {
// layout 0: trackers spread so the relay sits near the range limit of some links;
// layout 1: trackers 10-20 km apart at R = 100 km, the relay among them: every link
// is certain and only the distance term separates the plans (the search's worst case,
// where the relay spends most of a run).
HorizonPrediction paper_like(int horizon, int layout = 0) {
  HorizonPrediction p;
  const Vec2 spread[3] = {Vec2(0, 0), Vec2(60000, 40000), Vec2(-30000, 120000)};
  const Vec2 compact[3] = {Vec2(0, 0), Vec2(15000, 10000), Vec2(-5000, 15000)};
  const Vec2* c = layout == 0 ? spread : compact;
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

mobility::RelayState start_for(int layout) {
  mobility::RelayState start;
  start.position_m = layout == 0 ? Vec2(10000, 60000) : Vec2(3000, 8000);
  return start;
}

// Args: horizon F, layout.
void run(benchmark::State& state, Objective& obj) {
  const int layout = static_cast<int>(state.range(1));
  const auto pred = paper_like(static_cast<int>(state.range(0)), layout);
  PlannerSettings s;
  s.range_m = 100000.0;
  const mobility::RelayState start = start_for(layout);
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
static void BM_PlanBridge(benchmark::State& state) {
  BridgeObjective obj;
  run(state, obj);
}
static void BM_PlanHybrid(benchmark::State& state) {
  const int layout = static_cast<int>(state.range(1));
  const auto pred = paper_like(static_cast<int>(state.range(0)), layout);
  PlannerSettings s;
  s.range_m = 100000.0;
  const mobility::RelayState start = start_for(layout);
  for (auto _ : state) benchmark::DoNotOptimize(plan_hybrid(start, pred, s).objective_value);
}
BENCHMARK(BM_PlanSingleHop)->ArgsProduct({{1, 4}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanNearestPoint)->ArgsProduct({{1, 4}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanMidpoint)->ArgsProduct({{1, 4}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanHybrid)->ArgsProduct({{1, 4}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanBridge)->ArgsProduct({{1, 4}, {0, 1}})->Unit(benchmark::kMicrosecond);
// Longer exact horizons (branch and bound keeps them exact).
BENCHMARK(BM_PlanMidpoint)->ArgsProduct({{6, 8}, {0, 1}})->Unit(benchmark::kMillisecond);

// The registry index of `a` (benchmark arguments are integers).
static int algorithm_index(const sim::Algorithm& a) {
  const auto& names = sim::algorithm_names();
  return static_cast<int>(std::find(names.begin(), names.end(), a.name()) - names.begin());
}

// 1000 steps of published scenario `scenario` at F = 4 and range `range_m` with the
// given radio: planning, estimation and scoring together, as uavrelay-experiment runs them.
static void run_1000_steps(benchmark::State& state, int scenario, double range_m, radio::RadioKind radio_kind) {
  auto spec = mobility::published_scenario(scenario);
  spec.steps = 1000;
  const auto truth = mobility::generate_trajectory(spec);
  sim::RunSettings rs;
  rs.relay.algorithm = *sim::parse_algorithm(sim::algorithm_names().at(static_cast<std::size_t>(state.range(0))));
  rs.relay.horizon_steps = 4;
  rs.relay.range_m = range_m;
  rs.radio.kind = radio_kind;
  rs.radio.range_m = range_m;
  long unheard = 0;
  for (auto _ : state) {
    const auto run = sim::run_online(truth, rs);
    unheard = 0;
    for (const auto& row : run.rows) unheard += std::count(row.heard.begin(), row.heard.end(), false);
    benchmark::DoNotOptimize(run.rows.size());
  }
  if (radio_kind != radio::RadioKind::kIdeal) state.counters["unheard_tracker_steps"] = static_cast<double>(unheard);
  state.SetLabel(std::string(sim::to_string(rs.relay.algorithm)));
}

// Whole online relay steps (filter predictions + plan) in a real run: published
// scenario 1 at R = 100 km, the ideal radio.
static void BM_OnlineRun1000Steps(benchmark::State& state) { run_1000_steps(state, 1, 100000.0, radio::RadioKind::kIdeal); }
BENCHMARK(BM_OnlineRun1000Steps)
    ->Arg(algorithm_index(sim::Algorithm::kHybrid))
    ->Arg(algorithm_index(sim::Algorithm::kBridge))
    ->Arg(algorithm_index(*sim::parse_algorithm("regain")))
    ->Unit(benchmark::kMillisecond);

// The same under the disk radio at R = 15 km (published scenario 3): trackers are lost
// and regain plans on their grown disks (docs/planner-regain.md).
static void BM_DiskRadioRun1000Steps(benchmark::State& state) { run_1000_steps(state, 3, 15000.0, radio::RadioKind::kDisk); }
BENCHMARK(BM_DiskRadioRun1000Steps)
    ->Arg(algorithm_index(sim::Algorithm::kBridge))
    ->Arg(algorithm_index(*sim::parse_algorithm("regain")))
    ->Unit(benchmark::kMillisecond);

// One relay's planning step among several (issue 14): bridge, F = 4, N trackers in a
// 200 km square at R = 100 km and K - 1 other relays' plans as certain nodes.
// Args: N, K, radii (0: certain tracker positions, every link 0 or 1, the common case
// at these ranges; 1: the paper's radii k |v|, links near R uncertain, eq. 28 exact
// over N + K nodes).
static void BM_FleetPlanBridge(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), relays = static_cast<int>(state.range(1));
  const double k_s = state.range(2) == 0 ? 0.0 : 10.0;
  Rng rng(14);
  HorizonPrediction pred;
  std::vector<Vec2> c, v;
  for (int i = 0; i < n; ++i) {
    c.emplace_back(rng.uniform(-100000, 100000), rng.uniform(-100000, 100000));
    v.emplace_back(rng.uniform(-30, 30), rng.uniform(-30, 30));
  }
  for (int t = 1; t <= 4; ++t) {
    std::vector<Vec2> ct;
    std::vector<double> rt;
    for (std::size_t i = 0; i < c.size(); ++i) {
      ct.push_back(c[i] + 2.0 * t * v[i]);
      rt.push_back(k_s * v[i].norm());
    }
    pred.centers_m.push_back(ct);
    pred.radii_m.push_back(rt);
  }
  std::vector<std::vector<Vec2>> others;
  for (int k = 1; k < relays; ++k) others.push_back({Vec2(rng.uniform(-50000, 50000), rng.uniform(-50000, 50000))});
  add_certain_nodes(pred, others);
  PlannerSettings s;
  s.range_m = 100000.0;
  BridgeObjective obj;
  const mobility::RelayState start{Vec2(0, 0), 0.0, 30.0};
  for (auto _ : state) benchmark::DoNotOptimize(plan(start, obj, pred, s).objective_value);
}
BENCHMARK(BM_FleetPlanBridge)->Args({16, 3, 0})->Args({16, 3, 1})->Args({8, 3, 0})->Args({8, 3, 1})->Args({3, 2, 1})->Unit(benchmark::kMillisecond);
