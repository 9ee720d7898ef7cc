#pragma once
// The in-process engine: one run = one trajectory x one range x one algorithm x one
// horizon, stepped with the same TrackerNode / RelayNode step functions the DDS
// services call. Deterministic from one seed.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "uavrelay/radio/radio.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/nodes.hpp"
#include "uavrelay/sim/scoring.hpp"

namespace uavrelay::sim {

/// One step of a run, as the trace CSV stores it.
struct TraceRow {
  int step = 0;
  double t_s = 0.0;
  mobility::RelayState relay;
  std::vector<Vec2> truth_m;     ///< true tracker positions, roster order
  std::vector<Vec2> estimate_m;  ///< the relay's estimates used at this step, roster order
  std::vector<double> estimate_radius_m;  ///< their uncertainty radii k |v| (viewers; not in the trace CSV)
  StepScore score;
  std::vector<bool> heard;            ///< roster order: the relay fused telemetry of this step
  std::vector<double> sample_age_s;   ///< roster order: t_s minus the newest fused stamp (NaN: none yet)
  std::vector<std::string> missing;   ///< what the recording of this step lacks (empty: complete)
  /// Several relays (FleetSettings::relays > 1; empty with one): every relay's state,
  /// relay 1 first (`relay` is relay 1's), and whether its software was alive.
  std::vector<mobility::RelayState> relays;
  std::vector<bool> relay_alive;
  /// Several relays: what each one heard, [relay][tracker] (`heard` and `sample_age_s`
  /// are the first live relay's): a relay that heard nobody shows here, not only in
  /// its estimates. A dead relay: not heard, age NaN.
  std::vector<std::vector<bool>> relay_heard;
  std::vector<std::vector<double>> relay_age_s;
  /// Real-time recordings only (empty otherwise: no such columns): roster order, the
  /// first live relay's telemetry due at this step that had not arrived when it fused
  /// the step (with a simulated radio: delivered, but over the network after its step;
  /// fused late if it comes). Several relays: `relay_late` [relay][tracker] too.
  std::vector<bool> late;
  std::vector<std::vector<bool>> relay_late;
  /// Several relays: how many of them planned this step without a peer's plan they
  /// needed (late or silent, its writer alive: PlanExchange::missed). In process
  /// always 0; over DDS in real time an event, in lockstep also in `missing`.
  int plans_missed = 0;
};

/// t_s minus the stamp of the newest sample `bank` fused for `id` (NaN: none yet).
[[nodiscard]] double sample_age_s(const estimation::FilterBank& bank, mobility::UavId id, double t_s);

struct RunResult {
  std::vector<TraceRow> rows;
  std::vector<double> plan_ms;  ///< wall time of each relay step (only with a clock)
  bool interrupted = false;     ///< stopped early by the stop flag
};

/// Monotonic wall clock in seconds, injected by the driver (libraries read no clock).
using WallClock = std::function<double()>;

struct RunSettings {
  RelaySettings relay;
  SensorSettings sensors;
  std::uint64_t seed = 1;  ///< sensor noise: tracker i draws from derive_seed(seed, id_i)
  /// Which telemetry reaches the relay (run_online only; ideal: all of it, at once).
  /// Its range_m and seed are the run's: config::run_settings sets them.
  radio::RadioSettings radio;
  /// How many relays, how they coordinate, and injected relay faults (sim/fleet.hpp).
  /// One relay and no fault: the one-relay engine, byte for byte as before.
  FleetSettings fleet;
};

/// Sensor-noise seed of the scenario at `ordinal` (0-based place in its scenario
/// file) for experiment seed `seed`: the same for every algorithm, range and horizon,
/// and the one a mission of that scenario uses.
[[nodiscard]] inline std::uint64_t scenario_seed(std::uint64_t seed, std::size_t ordinal) {
  return derive_seed(seed, ordinal + 1);
}

/// Online model (the default): every step, each tracker senses its truth, the relay
/// ingests the samples that reach it and steps; scored on the true positions.
/// Whether a sample reaches the relay is the radio's (settings.radio): step k's
/// samples are judged on the trackers' true positions at k and the relay's position
/// after step k - 1 (step 0: all arrive, the relay starts among the trackers), and one
/// that arrives after d steps is fused at step k + d, in tracker order. Every tracker
/// senses every step, heard or not, so its noise draws do not depend on the radio.
/// Several relays (settings.fleet): each relay hears what the radio delivers to it
/// (radio::step_deliveries_to_relays: the relays forward over relay-relay links; a dead
/// relay hears nothing), steps by the rules of sim/fleet.hpp, and the row's estimates,
/// heard and ages are those of the first live relay.
[[nodiscard]] RunResult run_online(const mobility::Trajectory& truth, const RunSettings& settings,
                                   const WallClock& clock = {},
                                   const std::atomic<bool>* stop = nullptr);

/// The handover reference (issue #35, item 5): the fleet of `settings` flown as
/// run_online flies it until `from_step`, where relay `survivor` (0-based) goes on
/// alone: its own filters, state and samples in flight, the trackers' sensors where
/// they were, flown by run_online's one-relay loop. Its rows from `from_step` on, in
/// one relay's form. With relay 1 dying at D (dies_at_step), the fleet's survivor from
/// D on is what a lone relay would do from the survivor's state, if the survivor
/// re-plans for the new fleet at once. Throws std::invalid_argument for fewer than two
/// relays, a survivor not in the fleet or dead by then, or from_step outside 1..steps-1.
[[nodiscard]] RunResult run_alone_from(const mobility::Trajectory& truth, const RunSettings& settings, std::size_t survivor,
                                       std::size_t from_step, const WallClock& clock = {}, const std::atomic<bool>* stop = nullptr);

/// The authors' information model: the mean over `runs` Monte Carlo filter runs of
/// the estimated positions and velocities, per step and tracker ([step][tracker]).
struct AveragedEstimates {
  std::vector<std::vector<Vec2>> position_m;
  std::vector<std::vector<Vec2>> velocity_mps;
};
[[nodiscard]] AveragedEstimates averaged_estimates(const mobility::Trajectory& truth,
                                                   const SensorSettings& sensors,
                                                   const estimation::KalmanModel& filter, int runs,
                                                   std::uint64_t seed);

/// `paper` preset (paper-notes §6-11): heading sequences with greedy speed, F-step
/// blocks, min-aggregated single-hop, perfect look-ahead on the averaged estimates
/// (with the authors' one-step offset: the candidate at t + tau against the trackers
/// at t + tau - 1), scored on the averaged estimates.
[[nodiscard]] RunResult run_paper(const mobility::Trajectory& truth, const AveragedEstimates& estimates,
                                  const RelaySettings& relay, const WallClock& clock = {},
                                  const std::atomic<bool>* stop = nullptr);

/// Per-run totals (the summary.csv columns after the run's keys).
struct RunSummary {
  long steps = 0;
  long star_connected_steps = 0;
  long graph_connected_steps = 0;
  long star_feasible_steps = 0;
  long graph_feasible_steps = 0;
  double plan_ms_median = 0.0;
  double plan_ms_max = 0.0;
  long incomplete_steps = 0;  ///< rows recorded with something missing (TraceRow::missing)
  long outages = 0;           ///< find_outages(run).size()
  long regained_outages = 0;  ///< of those, the ones the network recovered from
  long reconnect_steps = 0;   ///< their steps summed: mean time to reconnect = this / regained_outages
  long plans_missed = 0;      ///< TraceRow::plans_missed summed: (step, relay) pairs planned without a peer's plan
};
[[nodiscard]] RunSummary summarize(const RunResult& run);

/// A maximal run of steps at which the network of relay and trackers (true positions,
/// disk graph of radius R) is not connected: the steps at which, with the disk radio,
/// some tracker cannot be heard at all.
struct Outage {
  int first_step = 0;
  int steps = 0;           ///< its length: the time to reconnect when regained
  bool regained = false;   ///< a connected step follows (false: the run ended in it)
  int feasible_steps = 0;  ///< of its steps, those at which some relay position connects (Section VI)
};
/// Every outage of `run`, in step order.
[[nodiscard]] std::vector<Outage> find_outages(const RunResult& run);

/// summarize() and find_outages() one row at a time, keeping no row (a recorder of a
/// long mission keeps this, not its rows: memory does not grow with the steps).
class RunTally {
 public:
  void add(const TraceRow& row);
  /// The totals so far; `plan_ms`: each relay step's planning time (the median and max).
  [[nodiscard]] RunSummary summary(const std::vector<double>& plan_ms = {}) const;
  [[nodiscard]] const std::vector<Outage>& outages() const { return outages_; }
  [[nodiscard]] std::optional<int> last_step() const { return last_step_; }

 private:
  RunSummary totals_;
  std::vector<Outage> outages_;
  bool in_outage_ = false;
  std::optional<int> last_step_;
};

}  // namespace uavrelay::sim
