#pragma once
// The per-step logic of one tracker UAV and of the relay UAV. These are the step
// functions both drivers call: the in-process engine (run.hpp) and the DDS services,
// so a lockstep multi-process run reproduces an in-process run exactly. Nothing here
// reads a clock or a global RNG: time is passed in, randomness is seeded.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/mobility/relay.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/planning/planner.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/sim/sensors.hpp"

namespace uavrelay::sim {

using Vec2 = Eigen::Vector2d;

/// One tracker's sensors: noisy telemetry of its true state. Its noise stream is
/// derive_seed(run_seed, id), so a tracker process draws exactly what the in-process
/// engine draws for it.
class TrackerNode {
 public:
  TrackerNode(mobility::UavId id, SensorSettings sensors, std::uint64_t run_seed);
  [[nodiscard]] estimation::TelemetrySample sense(const mobility::TrackerState& truth, double t_s);
  [[nodiscard]] mobility::UavId id() const { return id_; }

 private:
  mobility::UavId id_;
  SensorSettings sensors_;
  Rng rng_;
};

struct RelaySettings {
  Algorithm algorithm = Algorithm::kHybrid;
  int horizon_steps = 1;            ///< F
  double range_m = 100000.0;        ///< R
  double step_s = 2.0;              ///< t_s
  mobility::ControlSet controls;    ///< U
  double uncertainty_k_s = 10.0;    ///< r_i = k |v_i| (paper-notes §2)
  double start_heading_rad = 0.7853981633974483;  ///< 45 deg (authors' code)
  double bridge_lookahead_s = 600.0;  ///< how far ahead the bridge objective anticipates
  estimation::FilterBankSettings filter;
};

/// What the relay did at one step.
struct RelayStep {
  mobility::RelayState state;         ///< where the relay is at t_s
  std::vector<mobility::UavId> ids;   ///< trackers the relay knows, ascending
  std::vector<estimation::Estimate> estimates;  ///< their filters' estimates at t_s (state, covariance)
  /// The estimated horizontal positions, in `ids` order.
  [[nodiscard]] std::vector<Vec2> positions_m() const;
  std::optional<planning::PlanResult> plan;  ///< empty for the baseline or with no estimates
  bool single_hop_mode = false;       ///< hybrid: flew the single-hop plan
  mobility::RelayState next;          ///< where it will be at t_s + step_s
};

/// Another relay's announced plan, as this relay plans with it (several relays,
/// sim/fleet.hpp): its positions at t_s + tau step_s, tau = 1..F (a shorter list holds
/// its last position).
struct PeerPlan {
  std::vector<Vec2> positions_m;
};

/// The relay: a filter bank fed by telemetry, and the planner.
class RelayNode {
 public:
  /// `roster`: the trackers of the mission (others are rejected).
  RelayNode(RelaySettings settings, std::vector<mobility::UavId> roster);

  /// Fuses one telemetry sample (bad samples are counted, never thrown).
  estimation::SampleVerdict ingest(const estimation::TelemetrySample& sample);
  /// Counts a sample refused before the bank (the relay's telemetry gate).
  void reject(mobility::UavId id, estimation::SampleVerdict verdict) { bank_.reject(id, verdict); }

  /// One step at time t_s, after that step's telemetry: the relay's position now
  /// (the first step places it at the centroid of the estimates with the start
  /// heading; the baseline is at the centroid at every step), then the plan and the
  /// move to t_s + step_s. Online model: the planner sees the filters' predictions
  /// for t_s + tau step_s, tau = 1..F, with radii k |v|. `stop` ends the planner's
  /// search early (a planning deadline: the plan's status says so); empty = none.
  ///
  /// `peers`: the other relays' announced plans (several relays). They enter the
  /// prediction as certain nodes (planning::add_certain_nodes), so the plan maximises
  /// the connectivity of the joint graph; empty: the one-relay plan, unchanged.
  RelayStep step(double t_s, const planning::StopRule& stop = {}, const std::vector<PeerPlan>& peers = {});

  /// The centralised reference for two relays (planning::plan_joint_pair): this relay
  /// and `partner` planned together on this relay's estimates, both moved. `partner`
  /// must have the same settings; its RelayStep is written to `partner_out`.
  RelayStep step_joint(double t_s, RelayNode& partner, RelayStep& partner_out);

  /// Continues from a known state (a restarted relay resumes from the state it last
  /// published) instead of starting at the centroid.
  void resume(const mobility::RelayState& state) { state_ = state; }

  [[nodiscard]] const estimation::FilterBank& bank() const { return bank_; }
  [[nodiscard]] const RelaySettings& settings() const { return settings_; }

 private:
  /// The estimates known at t_s and the relay's position now (first step: placed at
  /// their centroid); false when there is nothing to plan on (`out.next` then set).
  bool observe(double t_s, RelayStep& out);
  /// The planner's view of the horizon from `out`'s estimates, with `peers` added.
  [[nodiscard]] planning::HorizonPrediction predict(double t_s, const RelayStep& out, const std::vector<PeerPlan>& peers) const;
  /// Plans on `pred` and flies the plan's first move (`out.plan`, `out.next`, the state).
  void fly(RelayStep& out, const planning::HorizonPrediction& pred, const planning::StopRule& stop);

  RelaySettings settings_;
  estimation::FilterBank bank_;
  std::optional<mobility::RelayState> state_;
  planning::PlannerSettings planner_settings_;
  std::unique_ptr<planning::RelayPlanner> planner_;
};

/// The planner `algorithm` plans with for `settings` (nullptr for a centroid rule).
/// Shared by the online relay and the `paper` preset.
[[nodiscard]] std::unique_ptr<planning::RelayPlanner> make_planner(const Algorithm& algorithm,
                                                                   const planning::PlannerSettings& settings);

}  // namespace uavrelay::sim
