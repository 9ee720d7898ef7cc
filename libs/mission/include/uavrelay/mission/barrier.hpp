#pragma once
// The clock's side of the protocol. Every participant announces readiness (StepDone
// step -1) until the first tick; the mission starts when all are ready. In lockstep,
// tick k + 1 goes out when every participant not known lost reported step k done; one
// that stays silent for `lost_after_s` is lost (the mission goes on without it) until
// it reports again. Losing an infrastructure participant (the recorder: nothing would
// be recorded) aborts the mission.
//
// With a window of W steps, tick k + 1 goes out once everyone live reported step
// k + 1 - W: the trackers can sense step k + 1 while the relay plans step k and the
// recorder writes step k - 1. Every participant still does every step in order
// (TickFollower) and the relay fuses step k's telemetry at step k only
// (TelemetryGate), so the outputs are those of W = 1; only the overlap changes.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace uavrelay::mission {

struct BarrierSettings {
  std::vector<std::string> participants;    ///< every name the clock waits for
  std::set<std::string> infrastructure;     ///< losing one of these aborts ("recorder")
  double lost_after_s = 6.0;                ///< lockstep: silent this long at one step = lost
  /// Infrastructure is waited for longer (0: as long as the rest): losing it aborts the
  /// mission, and a recorder that waits for a restarting relay is slow, not gone.
  double infrastructure_lost_after_s = 0.0;
  int window = 1;                           ///< steps that may be in flight at once (>= 1)
};

struct BarrierEvent {
  enum class Kind { kLost, kBack } kind;
  std::string name;
  std::int64_t step;  ///< the first step it did not report / the step it reported when it came back
};

enum class BarrierState {
  kWaiting,  ///< someone live has not finished the current step
  kAdvance,  ///< everyone live is done: the next tick may go out
  kAbort,    ///< an infrastructure participant was lost
};

class StepBarrier {
 public:
  explicit StepBarrier(BarrierSettings settings);
  /// A StepDone report (step -1: ready) at `now_s` (the poll() clock; omitted, only the
  /// tick times say how long a participant has been silent).
  void on_done(const std::string& name, std::int64_t step, double now_s = 0.0);
  /// Participants that never reported (not ready yet), sorted.
  [[nodiscard]] std::vector<std::string> not_ready() const;
  /// Tick `step` went out at `now_s`.
  void ticked(std::int64_t step, double now_s);
  /// Lockstep decision: may the tick after the last one go out? (It may once everyone
  /// live reported the step `window - 1` before the last tick.) Either mode: a
  /// participant behind that has been silent for `lost_after_s` (since the first tick it
  /// did not report, or its last report of a new step if later: one that lags but
  /// progresses is slow, not gone) is lost from then on (an event at that step); kAbort
  /// when it is infrastructure. In real time the clock ticks on whatever poll() says,
  /// and polls for the losses.
  BarrierState poll(double now_s);
  /// True when everyone live reported at least `step` (the end of the mission).
  [[nodiscard]] bool all_done(std::int64_t step) const;
  [[nodiscard]] const std::set<std::string>& lost() const { return lost_; }
  /// Everyone lost at some step of the mission (the clock went on without them).
  [[nodiscard]] const std::set<std::string>& ever_lost() const { return ever_lost_; }
  /// Lost / back events since the last call, in order.
  std::vector<BarrierEvent> take_events();
  [[nodiscard]] std::int64_t last_done(const std::string& name) const;
  /// Step reports the next tick still waits for (one per live participant behind):
  /// how many arrivals the clock may sleep through. 0 when it may tick.
  [[nodiscard]] std::size_t awaiting() const;

 private:
  /// The step everyone live must have reported before the next tick.
  [[nodiscard]] std::int64_t need() const { return step_ - settings_.window + 1; }
  /// When `name` fell behind: the time of the first tick it has not reported.
  [[nodiscard]] double behind_since_s(const std::string& name) const;
  BarrierSettings settings_;
  std::map<std::string, std::int64_t> done_;
  std::map<std::string, double> progressed_at_s_;  ///< when each one last reported a newer step
  std::set<std::string> lost_;
  std::set<std::string> ever_lost_;
  std::vector<BarrierEvent> events_;
  std::int64_t step_ = -1;
  std::map<std::int64_t, double> ticked_at_s_;  ///< tick times since the oldest a live participant has not reported
};

}  // namespace uavrelay::mission
