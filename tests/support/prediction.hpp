#pragma once
// Random tracker predictions for planner tests: n trackers uniform on a square of half
// side `spread_m`, velocities uniform in +-30 m/s, centres moving 2 s per step, radii
// `radius_k_s` |v| (the paper's k = 10 s by default; 0: certain positions).
#include <vector>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/planning/objectives.hpp"

namespace uavrelay::test {

inline planning::HorizonPrediction random_prediction(Rng& rng, int horizon, int n, double spread_m, double radius_k_s = 10.0) {
  using planning::Vec2;
  planning::HorizonPrediction p;
  std::vector<Vec2> c, v;
  for (int i = 0; i < n; ++i) {
    c.emplace_back(rng.uniform(-spread_m, spread_m), rng.uniform(-spread_m, spread_m));
    v.emplace_back(rng.uniform(-30, 30), rng.uniform(-30, 30));
  }
  for (int t = 1; t <= horizon; ++t) {
    std::vector<Vec2> ct;
    std::vector<double> rt;
    for (std::size_t i = 0; i < c.size(); ++i) {
      ct.push_back(c[i] + 2.0 * t * v[i]);
      rt.push_back(radius_k_s * v[i].norm());
    }
    p.centers_m.push_back(ct);
    p.radii_m.push_back(rt);
  }
  return p;
}

}  // namespace uavrelay::test
