#pragma once
// The live view's loop as a class over typed ports (uavrelay-view is its Fast DDS and
// WebSocket wiring; tests drive it in memory). The view takes no part in the steps: it
// reads what the relays and trackers publish and draws each step once, in order, as soon
// as it can be drawn whole, or with what it has once nothing more can come for it:
//  - whole: every relay's state, the lead relay's estimates (as many as its state
//    announces) and every tracker's truth;
//  - passed: a relay state three steps newer came, or every writer whose part is missing
//    has left (a tracker that ended or died, a relay; one never seen, once the clock has
//    left). No wall-clock wait: the last step is drawn whole once its truths are in,
//    whatever the machine's load.
// A step is the trace's row (sim::RowAssembler, as the recorder builds it): a relay
// without a state at k is drawn dead where it last was; a tracker without truth at k
// (a PX4 airframe's before its first fix) is drawn at the lead relay's estimate and the
// step says so. Steps go in the order of the steps begun: a step of which no sample came
// is not waited for (it is not drawn; the recorder's trace marks it). Steps older than any relay state (a view that joined late) are dropped:
// there is nowhere to draw the relays.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "uavrelay/mission/collector.hpp"
#include "uavrelay/mission/log_level.hpp"
#include "uavrelay/mission/plan_exchange.hpp"
#include "uavrelay/sim/trace_row.hpp"

namespace uavrelay::mission {

/// How many peers each reader of the view matches now (read before its samples are
/// taken, so that everything a writer that has left sent is already in the reader).
struct ViewPresence {
  std::vector<int> truth;      ///< per tracker, roster order
  std::vector<int> states;     ///< per relay
  std::vector<int> estimates;  ///< per relay
  int clock = 0;
};

/// What arrived since the last take (relays by 0-based index; `relay` names unused).
struct ViewerInput {
  std::vector<PlanIn> plans;  ///< the relays' plans (their waypoints p_1..p_F, ENU)
  std::vector<TruthIn> truth;
  std::vector<std::pair<std::size_t, RelayStateIn>> states;
  std::vector<std::pair<std::size_t, EstimateIn>> estimates;
  std::optional<std::int64_t> last_step;  ///< the clock's last tick came, announcing this step
};

/// One step as drawn.
struct ViewStep {
  std::int64_t step = 0;
  sim::TraceRow row;
  std::vector<bool> truth_known;  ///< roster order; false: drawn at the estimate
  bool relay_alive = true;        ///< relay 1's state came for this step
  /// Per relay, its newest plan made at this step or before (none: no plan yet). Plans
  /// are not part of a step's completeness: a step never waits for one.
  std::vector<std::optional<PlanIn>> plans;
};

struct ViewerSettings {
  std::vector<UavId> roster;
  std::size_t relays = 1;
  double range_m = 100000.0;
  double step_s = 1.0;
  double uncertainty_k_s = 10.0;  ///< the relays' k (estimate radii k |v|)
  bool exit_after_mission = false;  ///< end once the last step is shown (else: until stopped)
  double poll_s = 0.2;              ///< longest sleep between takes
  long progress_every = 500;        ///< a progress line per this many steps drawn
};

/// The step assembly alone (no ports): samples in, drawable steps out, in order.
class ViewAssembler {
 public:
  explicit ViewAssembler(const ViewerSettings& settings);
  /// Who matches now (before the samples taken at the same time are offered).
  void presence(const ViewPresence& p);
  void offer(const TruthIn& t);
  void offer(std::size_t relay, const RelayStateIn& s);
  void offer(std::size_t relay, const EstimateIn& e);
  void offer(const PlanIn& p);
  /// Every step that can be drawn now, in order.
  std::vector<ViewStep> ready();

  [[nodiscard]] std::int64_t shown() const { return shown_; }  ///< the newest step drawn (-1: none)
  [[nodiscard]] bool pending() const { return !partial_.empty(); }
  [[nodiscard]] bool clock_gone() const { return clock_.gone; }

 private:
  struct Partial {
    std::vector<std::optional<RelayStateIn>> state;        ///< per relay
    std::vector<std::map<UavId, EstimateIn>> estimates;    ///< per relay
    std::map<UavId, TruthIn> truth;
  };
  // A writer that has left: a reader matched once and matched no more.
  struct Presence {
    bool seen = false, gone = false;
    void update(int matched) {
      gone = seen && matched == 0;
      seen = seen || matched > 0;
    }
  };
  Partial& part_of(std::int64_t step);
  [[nodiscard]] bool left(const Presence& w) const { return w.gone || (!w.seen && clock_.gone); }
  [[nodiscard]] ViewStep draw(std::int64_t step, const Partial& part, std::size_t lead);

  ViewerSettings settings_;
  std::map<std::int64_t, Partial> partial_;
  std::vector<Presence> truth_writer_, state_writer_, estimate_writer_;
  Presence clock_;
  sim::RowAssembler rows_;
  std::vector<std::map<std::int64_t, PlanIn>> plans_;  ///< per relay, by the step planned at
  bool relay_state_seen_ = false;  ///< none yet: nowhere to draw the relays
  std::int64_t shown_ = -1;
  std::int64_t newest_state_ = -1;
};

class ViewerPorts {
 public:
  virtual ~ViewerPorts() = default;
  [[nodiscard]] virtual bool stop_requested() = 0;
  /// Sleeps until a sample may have arrived, at most `max_s`.
  virtual void wait(double max_s) = 0;
  /// The readers' matches now, then every sample waiting (without blocking).
  virtual void take(ViewPresence& presence, ViewerInput& in) = 0;
  /// One step drawn (the scene, the fixes).
  virtual void show(const ViewStep& step) = 0;
  /// Clients served so far (progress lines).
  [[nodiscard]] virtual long clients() = 0;
  using Level = LogLevel;
  virtual void say(Level level, const std::string& line) = 0;
};

class ViewerNode {
 public:
  ViewerNode(ViewerPorts& ports, ViewerSettings settings);
  /// Draws steps until stopped or (exit_after_mission) the mission is over: the last
  /// tick's step shown, or the clock gone and nothing left to draw. Returns true when it
  /// ended for the mission, false on a stop request.
  bool run();
  [[nodiscard]] long scenes() const { return scenes_; }
  [[nodiscard]] std::int64_t shown() const { return assembler_.shown(); }

 private:
  ViewerPorts& ports_;
  ViewerSettings settings_;
  ViewAssembler assembler_;
  long scenes_ = 0;
  std::int64_t last_step_ = -1;
};

}  // namespace uavrelay::mission
