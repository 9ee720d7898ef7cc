#pragma once
// The relay's loop as a class over typed ports and an injected clock (uavrelay-relay
// is its Fast DDS wiring; tests drive it with in-memory ports and simulated time). Per
// tick it gathers the step's telemetry through the telemetry gate (and, with a
// simulated radio, the radio's decisions), waits for the other relays' plans
// (several relays), fuses, plans with sim::RelayNode (the in-process engine's step,
// so lockstep runs are exact), and hands the estimates, the state and the plan to
// its ports; after a restart it resumes from the airframe's record. What happened
// comes back as log lines (said to the ports), counters and a typed end that the
// service turns into its exit status (README, "Exit status").
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "uavrelay/mission/log_level.hpp"
#include "uavrelay/mission/airframe.hpp"
#include "uavrelay/mission/gate.hpp"
#include "uavrelay/mission/miss_tally.hpp"
#include "uavrelay/mission/plan_exchange.hpp"
#include "uavrelay/mission/ticks.hpp"
#include "uavrelay/mission/timings.hpp"
#include "uavrelay/sim/nodes.hpp"

namespace uavrelay::mission {

/// The radio's decision of one step, as it arrived (RadioDelivery): one entry per
/// tracker of `uav_ids`.
struct RadioDecisionIn {
  std::int64_t step = 0;
  std::vector<std::uint32_t> uav_ids;
  std::vector<bool> delivered;
  std::vector<std::int32_t> hops;
  std::vector<std::int32_t> delay_steps;
};

/// What the relay knows of the clock between steps (TickFollower).
struct TickView {
  std::int64_t newest_step = -1;   ///< the newest tick announced (-1: none)
  std::int64_t current_step = -1;  ///< the step being flown
  double newest_t_s = 0.0;
  std::size_t backlog = 0;         ///< ticks waiting behind the current one
};

/// One tracker's estimate as the relay publishes it (TrackerEstimate).
struct EstimateOut {
  std::uint32_t uav_id = 0;
  estimation::Estimate estimate;
  bool stale = false;          ///< the tracker is lost (predicted from its filter)
  std::uint32_t samples_fused = 0;
  std::uint32_t samples_rejected = 0;
  bool heard = false;          ///< a sample of it was fused at this step
  double sample_age_s = 0.0;
};

/// One step's outputs (RelayState, RelayPlan, TrackerEstimate).
struct RelayStepOut {
  std::int64_t step = 0;
  double t_s = 0.0;
  sim::RelayStep relay;                        ///< state, plan, next
  std::vector<EstimateOut> estimates;          ///< published first, in `relay.ids` order
  std::vector<std::uint32_t> missed_uav_ids;   ///< trackers due and not here when fused
  std::vector<std::uint32_t> missed_plans;     ///< relays (1..K) planned without
  double compute_ms = 0.0;                     ///< the planner's wall time
  std::uint32_t rejected_total = 0;            ///< samples rejected so far, all trackers
};

/// What the relay reads and writes, and its time.
class RelayPorts {
 public:
  virtual ~RelayPorts() = default;
  [[nodiscard]] virtual double now_s() = 0;  ///< monotonic wall seconds
  [[nodiscard]] virtual bool stop_requested() = 0;
  /// Takes waiting ticks without blocking and says what is known of the clock.
  [[nodiscard]] virtual TickView ticks() = 0;
  virtual void take_telemetry(std::vector<IncomingSample>& out) = 0;
  virtual void take_decisions(std::vector<RadioDecisionIn>& out) = 0;
  virtual void take_peer_plans(std::vector<PlanIn>& out) = 0;
  /// Whether the tracker's telemetry writer (or another relay's plan writer, 0-based)
  /// is alive or matched.
  [[nodiscard]] virtual bool tracker_alive(std::uint32_t id) = 0;
  [[nodiscard]] virtual bool peer_alive(std::size_t relay) = 0;
  /// Sleeps until a sample may have arrived, at most `max_s`; `awaiting` samples are
  /// awaited (0: any).
  virtual void wait(double max_s, std::size_t awaiting) = 0;
  /// The airframe's own state when the step began (an autopilot's fix; nullopt: no
  /// fresh fix). Called only with RelayStepperSettings::autopilot.
  [[nodiscard]] virtual std::optional<mobility::RelayState> own_state(double step_began_s) = 0;
  virtual void fly_to(const mobility::RelayState& next) = 0;  ///< the autopilot's setpoint (autopilot only)
  /// Publishes one step (estimates, then state, then plan); the middleware's refusals
  /// are the port's to log.
  virtual void publish(const RelayStepOut& out) = 0;
  virtual void save_airframe(const AirframeRecord& record) = 0;
  using Level = LogLevel;
  virtual void say(Level level, const std::string& line) = 0;
};

struct RelayStepperSettings {
  sim::RelaySettings relay;
  std::vector<std::uint32_t> roster;
  ProtocolTimings timings;
  bool lockstep = true;
  int window = 1;              ///< steps in flight (lockstep_window; real time 1)
  double step_s = 2.0;
  bool radio = false;          ///< a simulated radio decides deliveries
  std::size_t relays = 1;      ///< K
  std::size_t self = 0;        ///< this relay, 0-based
  double plan_budget_ms = 0.0; ///< planning deadline per step (0: none)
  bool autopilot = false;      ///< own state from an autopilot (own_state, fly_to)
  double autopilot_max_age_s = 0.5;  ///< (for the log)
  std::string airframe_name;   ///< the record's file (for the log)
  /// Topic names for the log: tracker id -> telemetry topic, relay k (1..K) -> plan topic.
  std::function<std::string(std::uint32_t)> telemetry_topic;
  std::function<std::string(std::size_t)> plan_topic;
  std::string radio_topic;
};

class RelayStepper {
 public:
  /// `record`: the airframe's record found at start (a restart), if any; `run`: this
  /// mission's scenario and seed (the id comes with the first tick).
  RelayStepper(RelayPorts& ports, RelayStepperSettings settings, std::optional<AirframeRecord> record, MissionRun run);

  /// Between steps: takes every waiting sample into the gate (so no reader condition
  /// stays triggered) and says the gate's and the exchange's events. Returns how many
  /// samples the caller waits for besides the tick (always 0).
  std::size_t idle();

  enum class StepEnd {
    kDone,         ///< published; report the step done
    kSignalled,    ///< stop_requested()
    kRadioSilent,  ///< no radio decision within its wait: the mission is over (status 4)
  };
  /// Flies `tick`'s step.
  StepEnd step(const Tick& tick);

  /// The status after the last step: `status` (the tick source's end) made 3 when a
  /// lockstep step lacked telemetry or a plan; the misses said.
  [[nodiscard]] int fold_misses(int status);
  /// Sample verdicts per tracker (relay_samples.csv: uav_id,verdict,count; id 0:
  /// samples whose uav_id was not their topic's).
  void write_verdicts(std::ostream& out) const;
  /// The closing summary ("finished at step …; samples fused …").
  [[nodiscard]] std::string summary(int status) const;
  /// The counters said at the end (deadline steps, steps without a fix).
  void say_totals();

  [[nodiscard]] std::int64_t last_step() const { return step_; }
  [[nodiscard]] const MissTally& telemetry_missed() const { return telemetry_missed_; }
  [[nodiscard]] long plans_refused() const { return plans_refused_; }

 private:
  void drain_decisions();
  void log_rejection(std::uint32_t topic_id, std::uint32_t uav_id, std::int64_t step, const std::string& why);
  void say(RelayPorts::Level level, const std::string& line) { ports_.say(level, line); }
  void begin_run(const Tick& tick);
  /// Waits until `ready` (or a stop); false on a stop.
  template <class Ready, class Awaiting>
  bool gather(Ready ready, Awaiting awaiting);

  RelayPorts& ports_;
  RelayStepperSettings settings_;
  sim::RelayNode node_;
  TelemetryGate gate_;
  PlanExchange exchange_;
  std::optional<AirframeRecord> record_;
  MissionRun run_;
  std::vector<IncomingSample> early_;
  std::map<std::uint32_t, long> rejections_logged_;
  MissTally telemetry_missed_, plans_missed_;
  long plans_refused_ = 0, deadline_steps_ = 0, own_state_missing_ = 0;
  int resumed_logs_ = 0;
  std::int64_t step_ = -1;
  TickView view_;
};

/// Which field made a sample non-finite or implausible (for the log).
[[nodiscard]] std::string describe_rejection(const estimation::TelemetrySample& s, estimation::SampleVerdict v,
                                             const estimation::FilterBankSettings& limits);

}  // namespace uavrelay::mission
