#pragma once
// A relay's side of the plan exchange with the other relays (several relays, issue 14;
// the rules are sim/fleet.hpp's). Relay `self` of K plans at step t on the plans the
// relays before it made at t and on those the relays after it made at t - 1, so at each
// step it waits for exactly those: relay j < self's plan of step t, relay j > self's of
// step t - 1 (none at step 0). Relays announce on rt/relay<k>/plan; the caller feeds
// what arrives into offer().
//
// A peer that does not deliver within `wait_s` is lost: it is not a network node (not
// a peer in the board; its airframe loiters, docs/architecture.md) and is not waited
// for until a plan of it arrives again, so a dead relay costs one wait, not one per
// step. A peer whose writer left (transport liveliness, set_alive) is lost at once.
// Which plans arrive in time decides nothing else: in lockstep, when every relay
// lives, each waits for the same plans the in-process engine uses, so the mission's
// trace is the engine's bit for bit.
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "uavrelay/mobility/relay.hpp"

namespace uavrelay::mission {

struct PlanExchangeSettings {
  std::size_t relays = 1;  ///< K
  std::size_t self = 0;    ///< this relay's index, 0-based (relay<self + 1>)
  double wait_s = 2.0;     ///< longest wait per step for a peer not known lost
};

struct PlanIn {
  std::size_t relay = 0;   ///< 0-based index of the relay that announced it
  std::int64_t step = 0;   ///< the step it was made at
  std::vector<mobility::Vec2> positions_m;  ///< at step + 1 .. step + F
};

/// One relay's entry of the board this relay plans with (sim::AnnouncedPlan's fields).
struct BoardEntry {
  bool alive = true;
  std::int64_t step = -1;  ///< -1: no plan
  std::vector<mobility::Vec2> positions_m;
};

struct PeerEvent {
  enum class Kind { kLostSilent, kLostLiveliness, kBack } kind;
  std::size_t relay;  ///< 0-based
  std::int64_t step;
};

class PlanExchange {
 public:
  explicit PlanExchange(PlanExchangeSettings settings);
  /// A plan as it arrives (any order, repeats harmless). Returns false for one refused:
  /// not a peer's (this relay's own, an index beyond K), no positions, a position not
  /// finite, or (once stepping) a step more than 64 beyond this relay's. The caller
  /// counts and logs it.
  bool offer(const PlanIn& plan);
  /// Transport liveliness of peer `relay`'s plan writer (false: it died or left).
  void set_alive(std::size_t relay, bool alive);
  /// Starts step `step` at `now_s`.
  void begin_step(std::int64_t step, double now_s);
  /// True when every peer not lost delivered the plan this step needs, or the wait is
  /// over (those still missing are lost from now on).
  bool ready(double now_s);
  /// Plans the step still waits for: how many arrivals the relay may sleep through.
  [[nodiscard]] std::size_t awaiting() const;
  /// The board for this step: per relay (this one's entry empty), the newest plan at
  /// or before the step it is needed at, alive unless lost. sim::peers_for turns it
  /// into the peers to plan with.
  [[nodiscard]] std::vector<BoardEntry> board() const;
  std::vector<PeerEvent> take_events();
  /// Peers (0-based) whose plan this step needs had not arrived when it was planned
  /// although their writer lives (silent or late, not dead): in lockstep the
  /// in-process engine planned with it, so the step is incomplete. A peer whose writer
  /// left is the engine's dead relay, not a miss.
  [[nodiscard]] std::vector<std::size_t> missed() const;

 private:
  struct Peer {
    std::map<std::int64_t, std::vector<mobility::Vec2>> plans;  ///< by step
    bool lost = false;
    bool alive = true;
  };
  /// The step of relay `j`'s plan that step `step_` needs (-1: none).
  [[nodiscard]] std::int64_t needed(std::size_t j) const;
  [[nodiscard]] bool delivered(std::size_t j) const;

  PlanExchangeSettings settings_;
  std::vector<Peer> peers_;
  std::vector<PeerEvent> events_;
  std::int64_t step_ = -1;
  double deadline_s_ = 0.0;
};

}  // namespace uavrelay::mission
