#pragma once
// The limits of every configuration value, in one place: the YAML loaders and the
// command lines both check against these (docs/configuration.md, "Limits"). A value
// outside them is a configuration or usage error (status 2) before any work starts.
namespace uavrelay::config::limits {

/// Planning horizon F: the exact search visits up to 81^F control sequences.
inline constexpr int kMaxHorizon = 8;
/// Parallel runs of an experiment.
inline constexpr int kMaxJobs = 256;
/// Communication range R (km): far beyond any UAV radio, and R in metres stays finite.
inline constexpr double kMaxRangeKm = 10000.0;
/// Any speed (relay controls, random trackers), m/s.
inline constexpr double kMaxSpeedMps = 1000.0;
/// Randomly generated scenarios in one set.
inline constexpr int kMaxRandomScenarios = 100000;
/// Trackers of one scenario (random or fleet); the exact multi-hop probability is
/// O(3^N) when links are uncertain, so large N should plan single-hop.
inline constexpr int kMaxTrackers = 64;
/// Trackers the multi-hop algorithms (nearest-point, midpoint, hybrid, bridge) support:
/// their stage cost is eq. 28's exact connectivity probability over the relay and the
/// trackers, which network::connectivity_probability computes for at most 20 nodes
/// (O(3^(n-1)); already seconds per plan well before that). single-hop and
/// center-of-mass take up to kMaxTrackers.
inline constexpr int kMaxTrackersMultiHop = 19;
/// relay.count: relays per scenario (multi-hop planners: trackers + relays - 1 <= kMaxTrackersMultiHop).
inline constexpr int kMaxRelays = 4;
/// Steps of one scenario, run or flight log (10 M steps of 2 s are 231 days; a trace of
/// 3 trackers keeps about 2 GB of states).
inline constexpr long long kMaxSteps = 10000000;
/// network.radio.per_hop_delay_steps: a sample that takes longer is as good as lost.
inline constexpr int kMaxHopDelaySteps = 1000;
/// Tracker states of one trajectory (steps x trackers), and samples of one flight
/// log: about 1.5 GB at 48 bytes each, so memory runs out as a message, not a crash.
inline constexpr long long kMaxTrackerStates = 30000000;

/// Simulation step (scenario.step_s, a flight log's resampling step): from 100 steps a
/// second to one an hour.
inline constexpr double kMinStepS = 0.01;
inline constexpr double kMaxStepS = 3600.0;
/// Real-time speed-up (mission.time_scale, --time-scale): from 1000 times slower than
/// real time (a 2 s step every half hour) to 1000 times faster (a step every 2 ms;
/// faster than that, fly lockstep).
inline constexpr double kMinTimeScale = 0.001;
inline constexpr double kMaxTimeScale = 1000.0;
/// mission.lease_s: liveliness lease; every protocol wait is a multiple of it.
inline constexpr double kMinLeaseS = 0.1;
inline constexpr double kMaxLeaseS = 600.0;
/// mission.restart_limit: restarts per process in one mission.
inline constexpr int kMaxRestarts = 1000;
/// mission.observers: declared readers outside the mission.
inline constexpr int kMaxObservers = 16;
/// Any distance in the ENU frame (a start position, a start radius, a position noise):
/// the largest range, 10 000 km.
inline constexpr double kMaxDistanceM = kMaxRangeKm * 1000.0;
/// Any acceleration noise, m/s^2 (100 g).
inline constexpr double kMaxAccelMps2 = 1000.0;
/// Any altitude (estimation.altitude_m, mission.origin.alt_m), |m|: 100 km, the edge of space.
inline constexpr double kMaxAltitudeM = 100000.0;
/// Any heading, |deg| (a turn stays within (-180, 180)).
inline constexpr double kMaxHeadingDeg = 360.0;
/// Any duration setting that is not a step (network.uncertainty_k_s,
/// relay.bridge_lookahead_s): one day.
inline constexpr double kMaxDurationS = 86400.0;
/// Monte Carlo runs of the estimator figure (experiment.paper_estimate_runs, uavrelay-estimator --runs).
inline constexpr int kMaxEstimateRuns = 100000;
/// Waits a person sets on a command line (uavrelay-ctl --wait-s and --timeout-s,
/// uavrelay-clock --startup-timeout-s): one hour.
inline constexpr double kMaxWaitS = 3600.0;
/// DDS domain ids: Fast DDS's port mapping (7400 + 250 d + ...) stays below 65536 up to 232;
/// 230 keeps the user-unicast ports of 120 participants in range.
inline constexpr int kMaxDomainId = 230;

}  // namespace uavrelay::config::limits
