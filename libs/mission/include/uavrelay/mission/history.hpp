#pragma once
// How deep the histories of the topics that many writers share, or that carry one sample
// per tracker, must be for a fleet: no sample is ever crowded out of a KEEP_LAST history
// while it is still needed. Before this the depths were a constant 64 in the QoS
// profile: at 32 trackers a lockstep window of 3 puts 102 step reports and 96 estimates
// in flight, the oldest were dropped, and the clock declared participants silent.
//
// The bounds (docs/architecture.md, "Topics and QoS"):
//  - step reports (rt/sim/step_done, one topic for every participant): the clock's
//    reader holds the reports of the W steps in flight, one per participant and step,
//    and a participant's readiness announcements before the start; one step more
//    covers a participant that rejoins. Depth P (W + 1) on the reader and on each writer.
//  - a relay's estimates (rt/relay/estimates, one sample per tracker and step): the
//    recorder lags the relay by at most W steps. Depth N (W + 1) on the writer (a KEEP_LAST
//    writer drops its oldest unacknowledged sample) and the readers.
//  - health (rt/mission/health, every process): each writer keeps its last sample; a
//    ground station that joins gets one from each: twice the processes on the reader.
#include <cstddef>
#include <optional>
#include <string>

namespace uavrelay::mission {

struct FleetShape {
  std::size_t trackers = 0;
  std::size_t relays = 1;
  bool radio = false;   ///< a simulated radio process reports steps too
  int window = 1;       ///< lockstep window (1 in real time)
};

struct SharedHistories {
  int step_done = 0;        ///< reader and writers of the step reports
  int relay_estimates = 0;  ///< a relay's estimates writer and every reader of them
  int health = 0;           ///< readers of the health topic
};

/// The deepest history a mission may need; deeper would take more memory per topic than
/// a companion computer should give (about 300 kB of estimates): refused at load.
inline constexpr int kMaxSharedHistory = 4096;

/// Processes that report steps to the clock: relays, the recorder, trackers, the radio.
[[nodiscard]] std::size_t step_reporters(const FleetShape& fleet);

/// The depths `fleet` needs (at least the profile's 64 are kept: this gives minimums).
[[nodiscard]] SharedHistories shared_histories(const FleetShape& fleet);

/// The UDP receive buffer every participant of `fleet` should ask for (0: the kernel's
/// default is enough). Discovery is the burst: each of P + 1 participants announces itself
/// and its endpoints to every other at once, and at 64 trackers the default 208 KiB
/// buffers dropped tens of thousands of discovery datagrams (docs/performance.md, "Swarm
/// scale"). 32 KiB per participant above 16 trackers.
[[nodiscard]] int udp_receive_buffer_bytes(const FleetShape& fleet);

/// Why `fleet` cannot fly without losing samples (a depth above kMaxSharedHistory), with
/// the numbers; nullopt when it can.
[[nodiscard]] std::optional<std::string> check_shared_histories(const FleetShape& fleet);

}  // namespace uavrelay::mission
