#include <catch2/catch.hpp>
#include <cmath>

#include "uavrelay/sim/sensors.hpp"

using namespace uavrelay;

TEST_CASE("sensor noise has the configured mean and spread", "[sim][sensors]") {
  sim::SensorSettings settings;
  settings.noise = {0.5, 3.0, 0.2};
  settings.altitude_m = 100.0;
  mobility::TrackerState truth;
  truth.position_m = Eigen::Vector2d(10, 20);
  truth.velocity_mps = Eigen::Vector2d(30, 0);
  Rng rng(1);
  const int n = 40000;
  double sx = 0, sxx = 0, sz = 0, sv = 0, svv = 0, sa = 0, saa = 0;
  for (int k = 0; k < n; ++k) {
    const auto s = sim::sense(truth, 7, 0.0, settings, rng);
    REQUIRE(s.id == 7);
    sx += s.position_m.x() - 10;
    sxx += (s.position_m.x() - 10) * (s.position_m.x() - 10);
    sz += s.position_m.z() - 100;
    sv += s.velocity_mps.x() - 30;
    svv += (s.velocity_mps.x() - 30) * (s.velocity_mps.x() - 30);
    sa += s.accel_mps2.y();
    saa += s.accel_mps2.y() * s.accel_mps2.y();
  }
  REQUIRE(std::abs(sx / n) < 4 * 3.0 / std::sqrt(n));
  REQUIRE(std::abs(sz / n) < 4 * 3.0 / std::sqrt(n));
  REQUIRE(std::abs(sv / n) < 4 * 0.2 / std::sqrt(n));
  REQUIRE(std::sqrt(sxx / n) == Approx(3.0).epsilon(0.03));
  REQUIRE(std::sqrt(svv / n) == Approx(0.2).epsilon(0.03));
  REQUIRE(std::abs(sa / n) < 4 * 0.5 / std::sqrt(n));
  REQUIRE(std::sqrt(saa / n) == Approx(0.5).epsilon(0.03));
}
