#include "uavrelay/mobility/scenario.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

namespace uavrelay::mobility {
namespace {
constexpr double deg(double d) { return d * std::numbers::pi / 180.0; }
}  // namespace

std::vector<Vec2> Trajectory::positions_at(std::size_t step) const {
  std::vector<Vec2> out;
  out.reserve(ids.size());
  for (const TrackerState& s : states.at(step)) out.push_back(s.position_m);
  return out;
}

std::vector<std::vector<Vec2>> Trajectory::positions() const {
  std::vector<std::vector<Vec2>> out;
  out.reserve(states.size());
  for (std::size_t k = 0; k < states.size(); ++k) out.push_back(positions_at(k));
  return out;
}

void FleetSpec::validate() const {
  if (trackers.empty()) throw std::invalid_argument("fleet '" + name + "': no trackers");
  if (steps < 1) throw std::invalid_argument("fleet '" + name + "': steps must be >= 1");
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    throw std::invalid_argument("fleet '" + name + "': step_s must be > 0");
  }
  if (turn_interval_steps < 1) {
    throw std::invalid_argument("fleet '" + name + "': turn_interval_steps must be >= 1");
  }
  std::set<UavId> seen;
  for (const TrackerSpec& t : trackers) {
    const std::string who = "fleet '" + name + "' tracker " + std::to_string(t.id);
    if (!seen.insert(t.id).second) throw std::invalid_argument(who + ": duplicate id");
    if (t.turn_set_rad.empty()) throw std::invalid_argument(who + ": empty turn set");
    if (!t.start_m.allFinite() || !std::isfinite(t.heading_rad) || !std::isfinite(t.speed_mps) ||
        t.speed_mps < 0.0) {
      throw std::invalid_argument(who + ": start, heading and speed must be finite, speed >= 0");
    }
    for (double turn : t.turn_set_rad) {
      if (!std::isfinite(turn)) throw std::invalid_argument(who + ": non-finite turn");
    }
  }
}

Trajectory generate_trajectory(const FleetSpec& spec) {
  spec.validate();
  Rng rng(spec.seed);
  Trajectory traj;
  traj.name = spec.name;
  traj.step_s = spec.step_s;
  const std::size_t n = spec.trackers.size();
  std::vector<double> heading(n);
  std::vector<TrackerState> state(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TrackerSpec& t = spec.trackers[i];
    traj.ids.push_back(t.id);
    heading[i] = t.heading_rad;
    state[i].position_m = t.start_m;
    state[i].velocity_mps = t.speed_mps * Vec2(std::cos(t.heading_rad), std::sin(t.heading_rad));
  }
  const double ts = spec.step_s;
  traj.states.reserve(static_cast<std::size_t>(spec.steps));
  for (int k = 0; k < spec.steps; ++k) {
    const bool turn = k > 0 && k % spec.turn_interval_steps == 0;
    for (std::size_t i = 0; i < n; ++i) {
      const TrackerSpec& t = spec.trackers[i];
      Vec2 v_next = state[i].velocity_mps;
      if (turn) {
        heading[i] += t.turn_set_rad[rng.index(t.turn_set_rad.size())];
        v_next = t.speed_mps * Vec2(std::cos(heading[i]), std::sin(heading[i]));
      }
      // The turn is flown as a constant acceleration over step k (see TrackerState).
      state[i].accel_mps2 = (v_next - state[i].velocity_mps) / ts;
    }
    traj.states.push_back(state);
    for (std::size_t i = 0; i < n; ++i) {
      TrackerState& s = state[i];
      s.position_m += s.velocity_mps * ts + 0.5 * s.accel_mps2 * ts * ts;  // eq. 2
      s.velocity_mps += s.accel_mps2 * ts;
    }
  }
  return traj;
}

FleetSpec published_scenario(int index, std::uint64_t base_seed) {
  if (index < 1 || index > kPublishedScenarioCount) {
    throw std::invalid_argument("published scenario index must be in 1..20, got " +
                                std::to_string(index));
  }
  FleetSpec spec;
  spec.name = std::to_string(index);
  spec.seed = derive_seed(base_seed, static_cast<std::uint64_t>(index));
  const std::vector<double> standard{deg(-15.0), 0.0, deg(15.0)};
  spec.trackers = {
      {1, Vec2(0.0, 0.0), deg(45.0), 35.0, standard},
      {2, Vec2(500.0, 500.0), deg(0.0), 30.0, standard},
      {3, Vec2(0.0, 1000.0), deg(-90.0), 25.0, standard},
  };
  if (index >= 6 && index <= 10) spec.trackers[0].turn_set_rad = {0.0, deg(-3.75), deg(-7.5)};
  if (index >= 11) spec.trackers[0].turn_set_rad = {0.0, deg(3.75), deg(7.5)};
  return spec;
}

FleetSpec random_fleet(const RandomFleetOptions& o, std::uint64_t seed) {
  if (o.trackers < 1) throw std::invalid_argument("random fleet: trackers must be >= 1");
  if (o.speeds_mps.empty()) throw std::invalid_argument("random fleet: no speeds");
  Rng rng(derive_seed(seed, 0xF1EE7ULL));
  FleetSpec spec;
  spec.name = "random-" + std::to_string(o.trackers) + "-" + std::to_string(seed);
  spec.seed = derive_seed(seed, 1);
  spec.turn_interval_steps = o.turn_interval_steps;
  spec.step_s = o.step_s;
  spec.steps = o.steps;
  for (int i = 0; i < o.trackers; ++i) {
    TrackerSpec t;
    t.id = static_cast<UavId>(i + 1);
    const double r = o.start_radius_m * std::sqrt(rng.uniform01());
    const double a = rng.uniform(-std::numbers::pi, std::numbers::pi);
    t.start_m = Vec2(r * std::cos(a), r * std::sin(a));
    t.heading_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
    t.speed_mps = o.speeds_mps[rng.index(o.speeds_mps.size())];
    t.turn_set_rad = o.turn_set_rad;
    spec.trackers.push_back(t);
  }
  spec.validate();
  return spec;
}

}  // namespace uavrelay::mobility
