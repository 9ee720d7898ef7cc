#pragma once
// The simulated radio's step decision without DDS (uavrelay-radio is its wiring): the
// delivery of step k is decided from the relay's position of step k - 1 (published before
// the relay reported k - 1, so in lockstep it is here or on its way). A relay state that
// has not come within the radio's wait (mission/timings.hpp) is replaced by the newest one
// known, counted (such a decision is not the run's radio: the mission is incomplete); no
// relay state at all is the end of the mission (aborted).
#include <cstdint>
#include <map>
#include <optional>

#include <Eigen/Core>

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

 private:
  std::map<std::int64_t, Vec2> relay_at_;  // the last 64 states by step
  long stale_steps_ = 0;
};

}  // namespace uavrelay::mission
