#pragma once
// The recorder's step collector. Every step of the mission is handed out, in order,
// exactly once: complete when each source not known lost delivered its part, or
// incomplete (with what is missing named) when the step's wait ran out. Nothing is
// silently absent: a step whose data never comes is still a row, marked incomplete.
// A source that missed a whole wait is lost: later steps do not wait for it until it
// delivers again (from the step it delivers on), so one dead source costs one wait,
// not one per step.
//
// Sources: the truth of each tracker (simulation), and the state and estimates of
// each relay (names, so several relays, "relay<k>", fit without a new protocol).
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/mobility/relay.hpp"

namespace uavrelay::mission {

using estimation::UavId;

struct CollectorSettings {
  std::vector<UavId> roster;
  std::vector<std::string> relays{"relay"};
  double wait_s = 4.0;  ///< longest wait for one step's data
  /// Lockstep: a tracker's telemetry a relay missed (RelayStateIn::missed) makes the
  /// step incomplete ("relay_telemetry<id>", with several relays "relay<k>_telemetry<id>"):
  /// the in-process run fused that sample. Real time: not (an event, the trace's heard).
  /// The same for another relay's plan a relay planned without ("relay<k>_plan").
  bool telemetry_must_arrive = false;
};

struct RelayStateIn {
  std::string relay;
  std::int64_t step = 0;
  mobility::RelayState state;
  std::uint32_t estimate_count = 0;  ///< how many estimates belong to this state
  std::vector<UavId> missed;          ///< trackers whose telemetry due at this step the relay did not get in time
  std::vector<std::uint32_t> missed_plans;  ///< relays (1..K) whose plan this one planned the step without
};
struct EstimateIn {
  std::string relay;
  std::int64_t step = 0;
  UavId id = 0;
  mobility::Vec2 position_m = mobility::Vec2::Zero();
  bool heard = false;        ///< the relay fused telemetry of this step
  double sample_age_s = 0.0; ///< mission time minus the stamp of the newest fused sample
  mobility::Vec2 velocity_mps = mobility::Vec2::Zero();  ///< the estimate's (viewers draw its uncertainty k |v|)
};
struct TruthIn {
  UavId id = 0;
  std::int64_t step = 0;
  mobility::Vec2 position_m = mobility::Vec2::Zero();
};

/// One step as collected: per relay (settings order) and per tracker (roster order).
struct CollectedStep {
  std::int64_t step = 0;
  std::vector<std::optional<RelayStateIn>> relay;
  std::vector<std::vector<std::optional<EstimateIn>>> estimates;  ///< [relay][tracker]
  std::vector<std::optional<TruthIn>> truth;
  /// What is missing ("relay_state", "relay_estimates", "truth2", in lockstep
  /// "relay_telemetry3"; with several relays "relay2_state", "relay2_estimates",
  /// "relay2_telemetry3", "relay1_plan" (relay 1's plan, which another relay planned
  /// without)); empty = complete.
  std::vector<std::string> missing;
  [[nodiscard]] bool complete() const { return missing.empty(); }
};

struct CollectorEvent {
  enum class Kind { kLost, kBack } kind;
  std::string source;  ///< "relay", "truth2"
  std::int64_t step;
};

class StepCollector {
 public:
  explicit StepCollector(CollectorSettings settings);

  void offer(const TruthIn& t);
  void offer(const RelayStateIn& s);
  void offer(const EstimateIn& e);
  /// The clock announced `step` (steps up to it are due).
  void on_tick(std::int64_t step, double now_s);
  /// The next step, if it is complete or its wait ran out; call until nullopt.
  std::optional<CollectedStep> poll(double now_s);
  /// Hands out every remaining due step now, complete or not (the mission ended).
  std::vector<CollectedStep> drain_due();

  [[nodiscard]] std::int64_t next_step() const { return next_; }
  [[nodiscard]] std::int64_t newest_tick() const { return newest_tick_; }
  /// Data that came for a step already handed out (counted, dropped).
  [[nodiscard]] long late() const { return late_; }
  /// Samples the next row still waits for (the state and estimates of each relay not
  /// lost, each truth not lost); 0 when the next step is not due yet. How many
  /// arrivals the recorder may sleep through.
  [[nodiscard]] std::size_t awaiting() const;
  std::vector<CollectorEvent> take_events();

 private:
  struct Pending {
    std::vector<std::optional<RelayStateIn>> relay;
    std::vector<std::vector<std::optional<EstimateIn>>> estimates;
    std::vector<std::optional<TruthIn>> truth;
  };
  struct Source {
    bool lost = false;
    std::int64_t back_from = -1;  ///< while lost: the first step it delivered again
  };
  /// The pending entry of `step`, or nullptr for a step already handed out (counted late).
  Pending* accept(std::int64_t step);
  [[nodiscard]] Pending blank() const;
  /// The pending entry of the next step to write (`empty_` while nothing came for it).
  [[nodiscard]] const Pending& next_pending() const;
  void heard(const std::string& source, std::int64_t step);
  /// Whether `source` delivered its part of `p` (relay state, or a tracker's truth).
  [[nodiscard]] bool delivered(const Pending& p, const std::string& source) const;
  /// Whether `p` holds every part the collector waits for at `step`.
  [[nodiscard]] bool complete(const Pending& p, std::int64_t step) const;
  [[nodiscard]] bool waits_for(const std::string& source, std::int64_t step) const;
  CollectedStep emit(bool expired);
  [[nodiscard]] std::optional<std::size_t> relay_index(const std::string& r) const;
  [[nodiscard]] std::optional<std::size_t> tracker_index(UavId id) const;

  CollectorSettings settings_;
  Pending empty_;  ///< blank(), built once
  std::map<std::int64_t, Pending> pending_;
  std::map<std::string, Source> sources_;
  std::vector<CollectorEvent> events_;
  std::int64_t next_ = 0;
  std::int64_t newest_tick_ = -1;
  double due_since_s_ = 0.0;
  long late_ = 0;
};

[[nodiscard]] std::string truth_source(UavId id);

}  // namespace uavrelay::mission
