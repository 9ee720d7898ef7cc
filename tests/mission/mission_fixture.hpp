#pragma once
// The mission the relay and harness tests fly: published scenario 1, shortened, hybrid
// F = 2 at R = 1.5 km, noise seed 3.
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/sim/run.hpp"

namespace uavrelay::test {

inline mobility::Trajectory short_scenario(int steps) {
  auto spec = mobility::published_scenario(1);
  spec.steps = steps;
  return mobility::generate_trajectory(spec);
}

inline sim::RunSettings hybrid_settings() {
  sim::RunSettings s;
  s.relay.algorithm = sim::Algorithm::kHybrid;
  s.relay.horizon_steps = 2;
  s.relay.range_m = 1500.0;
  s.seed = 3;
  return s;
}

}  // namespace uavrelay::test
