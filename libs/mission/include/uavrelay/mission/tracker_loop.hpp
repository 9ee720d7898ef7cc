#pragma once
// A tracker's loop as a class over typed ports (uavrelay-tracker is its Fast DDS
// wiring; the mission harness drives it in memory): on each tick it senses and hands
// its telemetry and its truth to the ports. Where the telemetry comes from: In simulation: its trajectory and the
// simulated sensors (sim::TrackerNode). On a companion computer an autopilot adapter
// implements the same interface (px4_source.hpp); it must provide, per call:
//   - the measurement time on the mission clock (seconds; the clock's t_s),
//   - GNSS position and velocity in the mission's local ENU frame (metres, m/s;
//     convert from WGS-84 with a fixed origin shared by the swarm),
//   - IMU acceleration in ENU (m/s^2, gravity removed),
//   - as truth, the best the vehicle knows of itself (its autopilot's estimate).
// A sample the adapter cannot produce (no GNSS fix) is nullopt; the relay then
// predicts the tracker and flags its estimate stale.
#include <optional>

#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/sim/nodes.hpp"

namespace uavrelay::mission {

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  /// Telemetry for step `step` at mission time t_s.
  virtual std::optional<estimation::TelemetrySample> sample(std::int64_t step, double t_s) = 0;
  /// The true state (simulation only).
  virtual std::optional<mobility::TrackerState> truth(std::int64_t step) const = 0;
};

/// Simulation: the tracker's trajectory and the same seeded sensors as the
/// in-process engine (sim::TrackerNode, noise stream derive_seed(run_seed, id)).
class SimulatedSensors final : public SensorSource {
 public:
  SimulatedSensors(const mobility::Trajectory& trajectory, std::size_t index, sim::SensorSettings sensors,
                   std::uint64_t run_seed)
      : trajectory_(trajectory), index_(index), node_(trajectory.ids.at(index), sensors, run_seed) {}
  std::optional<estimation::TelemetrySample> sample(std::int64_t step, double t_s) override {
    const auto t = truth(step);
    if (!t) return std::nullopt;
    return node_.sense(*t, t_s);
  }
  std::optional<mobility::TrackerState> truth(std::int64_t step) const override {
    if (step < 0 || static_cast<std::size_t>(step) >= trajectory_.steps()) return std::nullopt;
    return trajectory_.states[static_cast<std::size_t>(step)][index_];
  }

 private:
  const mobility::Trajectory& trajectory_;
  std::size_t index_;
  sim::TrackerNode node_;
};

/// The truth a tracker publishes (SimTruth): horizontal state, at the mission's altitude.
struct TruthOut {
  std::int64_t step = 0;
  double t_s = 0.0;
  mobility::TrackerState state;
};

class TrackerPorts {
 public:
  virtual ~TrackerPorts() = default;
  virtual void publish_telemetry(const estimation::TelemetrySample& sample, std::int64_t step) = 0;
  virtual void publish_truth(const TruthOut& truth) = 0;
};

class TrackerLoop {
 public:
  TrackerLoop(SensorSource& sensors, TrackerPorts& ports) : sensors_(sensors), ports_(ports) {}
  /// Step `step` at mission time `t_s`: its telemetry (nothing without a fix), then its
  /// truth (nothing beyond the scenario or from an autopilot without one).
  void step(std::int64_t step, double t_s) {
    if (auto s = sensors_.sample(step, t_s)) ports_.publish_telemetry(*s, step);
    if (auto t = sensors_.truth(step)) ports_.publish_truth({step, t_s, *t});
  }

 private:
  SensorSource& sensors_;
  TrackerPorts& ports_;
};

}  // namespace uavrelay::mission
