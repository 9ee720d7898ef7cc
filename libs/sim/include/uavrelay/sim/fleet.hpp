#pragma once
// Several relays (issue 14). Each relay is its own RelayNode: it fuses the telemetry
// it hears and plans for itself on the plans the others announced (rt/relay<k>/plan
// over DDS), by priority: the live relays in index order, each planning on the plans
// of the relays before it made at this step and on those after it made at the step
// before, moved one step on (one round of Gauss-Seidel best response: deterministic,
// and every relay waits for at most K - 1 plans per step). The in-process engine
// (run_online with FleetSettings::relays > 1) and the relay services share these
// rules. A relay whose software died is not a network node: its airframe loiters
// where it was (trace: that position, alive 0) and the others plan without it, so its
// role (its place in the order and its part of the network) passes to the survivors
// through the plans they announce, never through its topics. docs/architecture.md,
// "Several relays".
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavrelay/sim/nodes.hpp"
#include "uavrelay/sim/scoring.hpp"

namespace uavrelay::sim {

enum class Coordination {
  kSequential,  ///< each relay plans for itself on the others' announced plans (the default; DDS)
  kJoint,       ///< centralised reference: both relays planned together (K = 2 only; in process)
};
[[nodiscard]] std::string_view to_string(Coordination c);

struct FleetSettings {
  int relays = 1;  ///< K
  Coordination coordination = Coordination::kSequential;
  /// Faults injected in process: relay k (1-based) -> the step from which its software
  /// is dead (it neither plans nor relays; its airframe loiters).
  std::map<int, int> dies_at_step;
};

/// Namespace of relay `k` (1-based) of a fleet of `count`: "relay" for a single relay
/// (its topics rt/relay/..., files relay_samples.csv), "relay<k>" with several
/// (rt/relay<k>/plan, relay<k>_samples.csv, the trace's relay<k>_ columns).
[[nodiscard]] std::string relay_namespace(int k, int count);
/// Every relay's namespace, relay 1 first: {"relay"} or {"relay1", ..., "relay<count>"}.
[[nodiscard]] std::vector<std::string> relay_names(int count);

/// The newest plan a relay announced: the step it was made at and its positions at
/// that step + tau, tau = 1..F.
struct AnnouncedPlan {
  bool alive = true;
  std::int64_t step = -1;  ///< -1: none yet
  std::vector<Vec2> positions_m;
};

/// The peers relay `self` (an index into `board`) plans with at `step`: every other
/// live relay whose newest plan is at most F - 1 steps old (F = its length), moved on by
/// its age (its positions from step + 1 on, the last held). A relay with no plan yet
/// is not a peer. Called after the relays before `self` announced this step's plans.
[[nodiscard]] std::vector<PeerPlan> peers_for(std::size_t self, std::int64_t step, std::span<const AnnouncedPlan> board);

/// A plan as the board holds it: the waypoints' positions (a relay with no plan, such
/// as one that lost every tracker, announces where it will be next).
[[nodiscard]] AnnouncedPlan announce(const RelayStep& s, std::int64_t step);

/// Scoring of one step with several relays, on the true positions: graph connected =
/// the disk graph of the live relays and the trackers (relay-relay links of the same
/// range R); star connected = every tracker within R of a live relay and the live
/// relays' own graph connected; graph feasible = network::relays_feasible with the
/// live relays' count (exact for up to 2, and for 3 with up to 16 trackers; an upper
/// bound beyond: network::relays_bound_kind); star feasible, for
/// more than one relay, the same bound (we have no separate single-hop bound for K
/// relays: an upper bound again). One relay: score_step. No live relay: the trackers'
/// own graph, never feasible star.
[[nodiscard]] StepScore score_fleet(std::span<const Vec2> live_relays_m, std::span<const Vec2> trackers_m, double range_m);

}  // namespace uavrelay::sim
