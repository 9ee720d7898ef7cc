// Micro-benchmarks of the paper's models. Run on one core:
//   taskset -c 0 build/release/bin/uavrelay-bench --benchmark_repetitions=5
// Figures and the machine are recorded in docs/performance.md.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <array>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/estimation/kalman.hpp"
#include "uavrelay/geometry/link_probability.hpp"
#include "uavrelay/network/bounds.hpp"
#include "uavrelay/network/connectivity.hpp"
#include "uavrelay/network/relay_bounds.hpp"
#include "uavrelay/radio/radio.hpp"

using namespace uavrelay;

static void BM_ConnectivityProbability(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng(1);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) p(a, b) = p(b, a) = rng.uniform(0.05, 0.95);
  for (auto _ : state) benchmark::DoNotOptimize(network::connectivity_probability(p));
  state.SetLabel(std::to_string(n) + " nodes, all edges fractional");
}
BENCHMARK(BM_ConnectivityProbability)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Unit(benchmark::kMicrosecond);

static void BM_ConnectivityProbabilityBinary(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng(2);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) p(a, b) = p(b, a) = rng.uniform01() < 0.3 ? 1.0 : 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(network::connectivity_probability(p));
}
BENCHMARK(BM_ConnectivityProbabilityBinary)->Arg(4)->Arg(16);

// eq. 28 over n nodes as the planner meets it with several relays: most links certain
// (0 or 1), arg 2 the percentage uncertain. Arg 1: 0 the exact recurrence, 1 the
// bounded one with its default 14 super-nodes (network::connectivity_probability_bounded);
// the bounded run reports its error against the exact value and its stated bound.
static Eigen::MatrixXd planner_like(int n, double fractional, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double u = rng.uniform01();
      p(a, b) = p(b, a) = u < fractional ? rng.uniform(0.05, 0.95) : (u < fractional + 0.25 ? 1.0 : 0.0);
    }
  }
  return p;
}
static void BM_ConnectivityMostlyCertain(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd p = planner_like(n, static_cast<double>(state.range(2)) / 100.0, 19);
  const bool bounded = state.range(1) == 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bounded ? network::connectivity_probability_bounded(p).value
                                     : network::connectivity_probability(p));
  }
  if (bounded) {  // the error against the exact value, and the bound the function states
    const network::BoundedConnectivity b = network::connectivity_probability_bounded(p);
    state.counters["error"] = b.value - network::connectivity_probability(p);
    state.counters["stated_bound"] = b.error_bound;
    state.counters["super_nodes_solved"] = b.nodes_solved;
  }
  state.SetLabel(bounded ? "bounded (contract certain links, 14 super-nodes exact)" : "exact recurrence");
}
BENCHMARK(BM_ConnectivityMostlyCertain)
    ->Args({12, 0, 10})->Args({12, 1, 10})->Args({16, 0, 10})->Args({16, 1, 10})->Args({19, 1, 10})
    ->Args({16, 0, 75})->Args({16, 1, 75})->Args({16, 0, 100})->Args({16, 1, 100})
    ->Unit(benchmark::kMicrosecond);

static void BM_RelayLinkProbability(benchmark::State& state) {
  // The paper's regime near the range limit, where the lens formula is evaluated.
  double d = 99800.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(geometry::relay_link_probability(100000.0, 300.0, d));
    d = d < 100200.0 ? d + 1.0 : 99800.0;
  }
}
BENCHMARK(BM_RelayLinkProbability);

static void BM_TrackerLinkProbability(benchmark::State& state) {
  // Partial overlap (the quadrature path): R = 100 km, r = 350 m and 250 m.
  const geometry::Vec2 ci(0, 0);
  double d = 99600.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(geometry::tracker_link_probability(100000.0, ci, 350.0, geometry::Vec2(d, 0), 250.0));
    d = d < 100400.0 ? d + 1.0 : 99600.0;
  }
  state.SetLabel("partial overlap, quadrature");
}
BENCHMARK(BM_TrackerLinkProbability);

static void BM_TrackerLinkProbabilityTrivial(benchmark::State& state) {
  const geometry::Vec2 ci(0, 0), cj(50000, 0);
  for (auto _ : state) benchmark::DoNotOptimize(geometry::tracker_link_probability(100000.0, ci, 350.0, cj, 250.0));
  state.SetLabel("certainly connected");
}
BENCHMARK(BM_TrackerLinkProbabilityTrivial);

static void BM_KalmanPredictUpdate(benchmark::State& state) {
  estimation::KalmanFilter kf(estimation::KalmanModel{});
  kf.initialize(estimation::Vec3(0, 0, 0), estimation::Vec3(30, 0, 0));
  Rng rng(3);
  estimation::Vec3 p(0, 0, 0);
  const estimation::Vec3 v(30, 0, 0);
  for (auto _ : state) {
    p.x() += 60.0;
    kf.predict(2.0, estimation::Vec3::Zero());
    kf.update(p + estimation::Vec3(rng.normal(), rng.normal(), 0.0), v);
    benchmark::DoNotOptimize(kf.estimate().x.data());
  }
}
BENCHMARK(BM_KalmanPredictUpdate);

static void BM_MultiHopFeasible(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng(4);
  std::vector<network::Vec2> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(rng.uniform(0, 3e5), rng.uniform(0, 3e5));
  for (auto _ : state) benchmark::DoNotOptimize(network::multi_hop_feasible(pts, 1e5));
}
BENCHMARK(BM_MultiHopFeasible)->Arg(3)->Arg(8)->Arg(16);

// The K = 3 bound's worst case (issue #35, item 6): N trackers that two relays cannot
// connect, the upper bound's necessary conditions allow three, and three cannot, so
// the exact search tries every candidate. Arg 1: 0 the exact search, 1 the upper bound
// (its peer, on the same instance).
static void BM_ThreeRelaysRefused(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double range_m = 1e5;
  Rng rng(6);
  std::vector<network::Vec2> pts;
  bool found = false;
  for (int attempt = 0; attempt < 100000 && !found; ++attempt) {
    pts.clear();
    for (int i = 0; i < n; ++i) pts.emplace_back(rng.uniform(0, 5e5), rng.uniform(0, 5e5));
    std::array<network::Vec2, 3> w;
    if (!network::relays_feasible(pts, range_m, 2) && network::relays_upper_bound(pts, range_m, 3) &&
        !network::find_three_relay_points(pts, range_m, w)) {
      found = true;
    }
  }
  if (!found) state.SkipWithError("no instance of the worst case drawn");
  std::array<network::Vec2, 3> w;
  for (auto _ : state) {
    if (state.range(1) == 0) {
      benchmark::DoNotOptimize(network::find_three_relay_points(pts, range_m, w));
    } else {
      benchmark::DoNotOptimize(network::relays_upper_bound(pts, range_m, 3));
    }
  }
  state.SetLabel(std::to_string(n) + (state.range(1) == 0 ? " trackers, exact" : " trackers, upper bound"));
}
BENCHMARK(BM_ThreeRelaysRefused)
    ->Args({3, 0})->Args({3, 1})->Args({8, 0})->Args({8, 1})->Args({16, 0})->Args({16, 1})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

// One step of a radio model for N trackers spread over about 2R (issue #12's target:
// <= 2 us for N = 16). Arg 0: N; arg 1: 0 ideal, 1 disk with 10 % loss, 2 fading.
static void BM_RadioDeliver(benchmark::State& state) {
  radio::RadioSettings s;
  s.kind = state.range(1) == 0 ? radio::RadioKind::kIdeal
                               : (state.range(1) == 1 ? radio::RadioKind::kDisk : radio::RadioKind::kFading);
  s.range_m = 1000.0;
  s.link_loss = state.range(1) == 1 ? 0.1 : 0.0;
  const radio::Radio r(s);
  Rng rng(5);
  std::vector<radio::Vec2> trackers(static_cast<std::size_t>(state.range(0)));
  for (auto& t : trackers) t = radio::Vec2(rng.uniform(-1000, 1000), rng.uniform(-1000, 1000));
  std::int64_t step = 0;
  for (auto _ : state) benchmark::DoNotOptimize(r.deliver(step++, radio::Vec2::Zero(), trackers));
}
BENCHMARK(BM_RadioDeliver)->Args({3, 1})->Args({16, 0})->Args({16, 1})->Args({16, 2})->Unit(benchmark::kMicrosecond);
