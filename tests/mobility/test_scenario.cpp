#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "uavrelay/mobility/scenario.hpp"

using namespace uavrelay::mobility;

TEST_CASE("published scenarios have the authors' starts, speeds and turn sets", "[mobility][scenario]") {
  for (int k = 1; k <= 20; ++k) {
    const FleetSpec spec = published_scenario(k);
    REQUIRE(spec.trackers.size() == 3);
    REQUIRE(spec.steps == 5120);
    REQUIRE(spec.step_s == 2.0);
    REQUIRE(spec.trackers[2].start_m == Vec2(0, 1000));
    REQUIRE(spec.trackers[0].speed_mps == 35.0);
    const auto& t1 = spec.trackers[0].turn_set_rad;
    if (k <= 5) REQUIRE(t1[2] == Approx(15 * std::numbers::pi / 180));
    if (k >= 6 && k <= 10) REQUIRE(t1[2] == Approx(-7.5 * std::numbers::pi / 180));
    if (k >= 11) REQUIRE(t1[2] == Approx(7.5 * std::numbers::pi / 180));
  }
  REQUIRE_THROWS(published_scenario(0));
  REQUIRE_THROWS(published_scenario(21));
}

TEST_CASE("trajectories are deterministic in the seed and obey the kinematics", "[mobility][scenario]") {
  const Trajectory a = generate_trajectory(published_scenario(3));
  const Trajectory b = generate_trajectory(published_scenario(3));
  const Trajectory c = generate_trajectory(published_scenario(4));
  REQUIRE(a.steps() == 5120);
  bool differs = false;
  for (std::size_t k = 0; k < a.steps(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      REQUIRE(a.states[k][i].position_m == b.states[k][i].position_m);
      differs = differs || a.states[k][i].position_m != c.states[k][i].position_m;
    }
  }
  REQUIRE(differs);
  const FleetSpec spec = published_scenario(3);
  for (std::size_t k = 0; k + 1 < a.steps(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& s = a.states[k][i];
      const auto& n = a.states[k + 1][i];
      REQUIRE((n.position_m - (s.position_m + s.velocity_mps * 2.0 + 0.5 * s.accel_mps2 * 4.0)).norm() < 1e-9);
      REQUIRE(n.velocity_mps.norm() == Approx(spec.trackers[i].speed_mps));
      // Acceleration only over the steps that start at a turn (k > 0, k % 64 == 0).
      if (k % 64 != 0 || k == 0) REQUIRE(s.accel_mps2.norm() == 0.0);
    }
  }
}

TEST_CASE("turns are drawn uniformly from the turn set", "[mobility][scenario]") {
  FleetSpec spec = published_scenario(1);
  spec.steps = 64 * 3001 + 1;
  const Trajectory t = generate_trajectory(spec);
  int counts[3] = {0, 0, 0};
  for (std::size_t k = 64; k + 1 < t.steps(); k += 64) {
    const auto& before = t.states[k][1].velocity_mps;
    const auto& after = t.states[k + 1][1].velocity_mps;
    const double turn = std::remainder(std::atan2(after.y(), after.x()) - std::atan2(before.y(), before.x()), 2 * std::numbers::pi);
    const int idx = static_cast<int>(std::lround(turn / (15 * std::numbers::pi / 180))) + 1;
    REQUIRE(idx >= 0);
    REQUIRE(idx <= 2);
    ++counts[idx];
  }
  for (int c : counts) REQUIRE(std::abs(c - 1000) < 4 * std::sqrt(3000 * (1.0 / 3) * (2.0 / 3)));
}

TEST_CASE("random fleets of any size are valid and deterministic", "[mobility][scenario]") {
  RandomFleetOptions o;
  o.trackers = 8;
  o.steps = 300;
  const FleetSpec a = random_fleet(o, 5), b = random_fleet(o, 5), c = random_fleet(o, 6);
  REQUIRE(a.trackers.size() == 8);
  for (std::size_t i = 0; i < 8; ++i) {
    REQUIRE(a.trackers[i].start_m == b.trackers[i].start_m);
    REQUIRE(a.trackers[i].start_m.norm() <= o.start_radius_m);
    REQUIRE(a.trackers[i].id == i + 1);
  }
  REQUIRE(a.trackers[0].start_m != c.trackers[0].start_m);
  REQUIRE(generate_trajectory(a).steps() == 300);
}

TEST_CASE("fleet validation names the problem", "[mobility][scenario]") {
  FleetSpec s = published_scenario(1);
  s.trackers.clear();
  REQUIRE_THROWS_WITH(s.validate(), Catch::Contains("no trackers"));
  s = published_scenario(1);
  s.step_s = 0;
  REQUIRE_THROWS_WITH(s.validate(), Catch::Contains("step_s"));
  s = published_scenario(1);
  s.trackers[1].id = 1;
  REQUIRE_THROWS_WITH(s.validate(), Catch::Contains("duplicate"));
}
