#pragma once
// The simulated radio's step decision without DDS (uavrelay-radio is its wiring): the
// delivery of step k is decided from the relay's position of step k - 1 (published before
// the relay reported k - 1, so in lockstep it is here or on its way). A relay state that
// has not come within the radio's wait (mission/timings.hpp) is replaced by the newest one
// known, counted (such a decision is not the run's radio: the mission is incomplete); no
// relay state at all is the end of the mission (aborted).
//
// Several relays (issue #35, item 3): the radio follows every relay's state, decides
// step k for all of them at once (radio::step_deliveries_to_relays: relays forward over
// relay-relay links) and publishes one decision per live relay. A relay that dies by
// the mission's plan (relay.dies_at_step) is dead from that step on: not waited for,
// neither hearing nor forwarding, no decision. One that dies unplanned is decided from
// its newest state, counted stale, as one relay is; once its state writer is gone the
// radio stops waiting for it (else every later step would wait the radio's wait) and,
// among several relays, it is no node (its software forwarded; nothing is delivered
// to it).
//
// In real time (issue #35, item 4) the radio decides each step as its tick arrives, on
// the wall clock: from each relay's newest state (k - 1's when it came in time, else an
// older one: counted and said, an event as every real-time lateness is, not an
// incomplete mission); it waits only while a live relay has sent no state at all (up to
// the same wait, then the mission is aborted as in lockstep). The relay's gate drops
// what is not delivered and fuses a delivered sample that came over the network after
// its step late (the trace's tracker<i>_late column).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uavrelay/mission/log_level.hpp"
#include "uavrelay/mission/ticks.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/radio/radio.hpp"

namespace uavrelay::mission {

class RadioRelayTrack {
 public:
  using Vec2 = Eigen::Vector2d;
  /// A relay state of `step` arrived.
  void on_relay_state(std::int64_t step, const Vec2& position_m);
  /// True when the state step k's decision needs (k - 1's; nothing for step 0) is here.
  [[nodiscard]] bool ready(std::int64_t step) const;
  struct Basis {
    Vec2 relay_m = Vec2::Zero();
    bool stale = false;               ///< decided from an older state (the newest known)
    std::int64_t from_step = -1;      ///< the step of the state used (-1: step 0, none needed)
  };
  /// What step k is decided from once its wait is over: k - 1's state, else the newest
  /// known (stale, counted), else nothing (no relay state at all: abort).
  [[nodiscard]] std::optional<Basis> basis(std::int64_t step);
  [[nodiscard]] long stale_steps() const { return stale_steps_; }
  /// No state of this relay has come yet.
  [[nodiscard]] bool empty() const { return relay_at_.empty(); }

 private:
  std::map<std::int64_t, Vec2> relay_at_;  // the last 64 states by step
  long stale_steps_ = 0;
};

/// One relay's state as the radio reads it: `relay` 0-based (relay 1 is 0).
struct RadioRelayStateIn {
  std::size_t relay = 0;
  std::int64_t step = 0;
  RadioRelayTrack::Vec2 position_m = RadioRelayTrack::Vec2::Zero();
};

/// One step's decision for one relay as the radio publishes it (RadioDelivery, on
/// that relay's radio topic).
struct RadioDecisionOut {
  std::size_t relay = 0;  ///< 0-based
  std::int64_t step = 0;
  double t_s = 0.0;
  std::vector<std::uint32_t> uav_ids;       ///< roster order
  std::vector<radio::Delivery> deliveries;  ///< one per tracker
};

/// What the radio reads and writes, and its time.
class RadioPorts {
 public:
  virtual ~RadioPorts() = default;
  [[nodiscard]] virtual double now_s() = 0;  ///< monotonic wall seconds
  [[nodiscard]] virtual bool stop_requested() = 0;
  /// Takes waiting ticks and relay states without blocking.
  virtual void take_relay_states(std::vector<RadioRelayStateIn>& out) = 0;
  /// Sleeps until a relay state may have arrived, at most `max_s`.
  virtual void wait(double max_s) = 0;
  /// False once relay `relay`'s state writer is gone (its liveliness lost): its state
  /// of k - 1 will not come, so the radio does not wait for it (it decides from the
  /// newest known, counted, as after the wait). Default: alive.
  [[nodiscard]] virtual bool relay_writer_alive(std::size_t /*relay*/) { return true; }
  /// false: the middleware refused it.
  [[nodiscard]] virtual bool publish(const RadioDecisionOut& decision) = 0;
  using Level = LogLevel;
  virtual void say(Level level, const std::string& line) = 0;
};

/// The radio's loop (uavrelay-radio): per tick k, the live relays' states of step k - 1
/// waited for (up to `relay_wait_s`), then the deliveries of step k decided from the
/// mission's truth as the in-process run decides them (radio::step_deliveries_to_relays).
class RadioNode {
 public:
  /// `relay_topics`: where each relay's state comes from (relay 1 first; for the log),
  /// so their count is K. `dies_at_step`: relay (1-based) -> the first step it is dead
  /// (sim::FleetSettings::dies_at_step). `realtime`: decide at each tick from the newest
  /// relay states (above).
  RadioNode(RadioPorts& ports, const radio::Radio& model, const mobility::Trajectory& truth, double relay_wait_s,
            std::vector<std::string> relay_topics, std::map<int, int> dies_at_step = {}, bool realtime = false);
  /// Between steps: takes the relay states that came. Returns 0 (nothing else awaited).
  std::size_t idle();
  enum class StepEnd {
    kDone,            ///< decided and published
    kSignalled,       ///< stop_requested()
    kNoRelayState,    ///< no relay state heard at all: the mission cannot go on with this radio (status 4)
    kRefused,         ///< the middleware refused the decision (status 1)
  };
  StepEnd step(const Tick& tick);
  /// The status after the last step: in lockstep `status` made 3 when a step was
  /// decided from an older relay state (not the run's radio); in real time unchanged.
  [[nodiscard]] int fold(int status) const;
  /// The closing line ("complete at step …: n samples delivered …").
  [[nodiscard]] std::string summary(int status) const;
  /// Steps decided from an older state of some relay (each relay's counted).
  [[nodiscard]] long stale_steps() const;

 private:
  [[nodiscard]] bool alive(std::size_t relay, std::int64_t step) const;
  RadioPorts& ports_;
  const radio::Radio& model_;
  const mobility::Trajectory& truth_;
  double relay_wait_s_;
  std::vector<std::string> relay_topics_;
  std::map<int, int> dies_at_step_;
  bool realtime_ = false;
  std::vector<RadioRelayTrack> tracks_;
  long undelivered_ = 0, delivered_ = 0, delayed_ = 0;
  std::int64_t step_ = -1;
};

}  // namespace uavrelay::mission
