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

}  // namespace uavrelay::config::limits
