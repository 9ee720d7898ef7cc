#pragma once
// Tracker mobility: target-following trackers that fly straight at constant speed
// and change heading every `turn_interval_steps` by a value drawn uniformly from
// their turn set (paper-notes, "The published scenario set").
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "uavrelay/core/rng.hpp"

namespace uavrelay::mobility {

using Vec2 = Eigen::Vector2d;
using UavId = std::uint32_t;

/// True kinematic state of a tracker at one step (ENU plane, SI). `accel_mps2` is
/// the constant acceleration over the step that follows, so the truth obeys the
/// estimator's model exactly: p' = p + v ts + a ts^2 / 2, v' = v + a ts (eq. 2).
struct TrackerState {
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
  Vec2 accel_mps2 = Vec2::Zero();
};

/// Trajectories of N trackers on a common step grid: states[step][tracker].
struct Trajectory {
  std::string name;
  double step_s = 2.0;
  std::vector<UavId> ids;
  std::vector<std::vector<TrackerState>> states;

  [[nodiscard]] std::size_t steps() const { return states.size(); }
  [[nodiscard]] std::size_t trackers() const { return ids.size(); }
  [[nodiscard]] std::vector<Vec2> positions_at(std::size_t step) const;
  /// positions_at for every step.
  [[nodiscard]] std::vector<std::vector<Vec2>> positions() const;
};

struct TrackerSpec {
  UavId id = 1;
  Vec2 start_m = Vec2::Zero();
  double heading_rad = 0.0;
  double speed_mps = 30.0;
  std::vector<double> turn_set_rad;  ///< heading changes drawn uniformly at each turn
};

struct FleetSpec {
  std::string name;
  std::vector<TrackerSpec> trackers;
  int turn_interval_steps = 64;  ///< turns happen at steps k > 0 with k % interval == 0
  double step_s = 2.0;
  int steps = 5120;
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument on no trackers, steps < 1, step_s <= 0, interval < 1,
  /// an empty turn set, duplicate ids or non-finite values.
  void validate() const;
};

/// Generates the trajectories of a fleet. Same spec (including seed) -> same bytes.
/// Draw order: at every turn step, one draw per tracker in the order listed.
[[nodiscard]] Trajectory generate_trajectory(const FleetSpec& spec);

/// Seed of the published set; scenario k draws from derive_seed(kPublishedSeed, k).
inline constexpr std::uint64_t kPublishedSeed = 20240101;
inline constexpr int kPublishedScenarioCount = 20;

/// Published scenario `index` in 1..20 (paper-notes): 3 trackers from (0,0),
/// (500,500), (0,1000) m, headings 45, 0, -90 deg, speeds 35, 30, 25 m/s, turns every
/// 64 steps from {-15, 0, +15} deg; tracker 1 turns by -{0, 3.75, 7.5} deg in
/// scenarios 6-10 and +{0, 3.75, 7.5} deg in 11-20. 5120 steps of 2 s.
[[nodiscard]] FleetSpec published_scenario(int index, std::uint64_t base_seed = kPublishedSeed);

/// Options of the general N-tracker generator.
struct RandomFleetOptions {
  int trackers = 3;
  double start_radius_m = 1000.0;                   ///< starts uniform on this disk
  std::vector<double> speeds_mps{25.0, 30.0, 35.0}; ///< each tracker draws one
  std::vector<double> turn_set_rad{-0.2617993877991494, 0.0, 0.2617993877991494};
  int turn_interval_steps = 64;
  double step_s = 2.0;
  int steps = 5120;
};

/// A random fleet of any size: ids 1..N, uniform start on a disk, uniform heading,
/// speed drawn from the set. Deterministic in `seed`.
[[nodiscard]] FleetSpec random_fleet(const RandomFleetOptions& options, std::uint64_t seed);

}  // namespace uavrelay::mobility
