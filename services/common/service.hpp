#pragma once
// What every uavrelay service shares: the mission (config + the scenario's
// trajectory and seed), the participant, signal-driven shutdown, logging, and the
// conversions between library types and IDL messages.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/transport/participant.hpp"
#include "uavrelay/transport/topics.hpp"
#include "uavrelay_msgs/msg/ClockTickPubSubTypes.h"
#include "uavrelay_msgs/msg/RelayPlanPubSubTypes.h"
#include "uavrelay_msgs/msg/RelayStatePubSubTypes.h"
#include "uavrelay_msgs/msg/SimTruthPubSubTypes.h"
#include "uavrelay_msgs/msg/StepDonePubSubTypes.h"
#include "uavrelay_msgs/msg/TrackerEstimatePubSubTypes.h"
#include "uavrelay_msgs/msg/TrackerTelemetryPubSubTypes.h"

namespace uavrelay::services {

namespace msg = uavrelay_msgs::msg;

/// The mission as one service sees it.
struct Mission {
  config::MissionConfig config;
  mobility::Trajectory trajectory;  ///< the scenario's trajectory (truth for simulation)
  std::uint64_t run_seed = 0;       ///< sim::scenario_seed(config.seed, place of the scenario)
  std::string qos_file;             ///< resolved
};

/// The command-line options every service shares: --config MISSION.yaml, --domain N.
struct MissionOptions {
  std::string file = "configs/missions/paper.yaml";
  int domain = -1;  ///< >= 0 overrides the mission's domain id
};
void add_mission_options(CLI::App& app, MissionOptions& options);

/// Loads the mission file; `domain_override` >= 0 replaces its domain id.
/// Throws config::ConfigError (exit 2) on a bad file or an unknown scenario id.
Mission load_mission(const std::string& file, int domain_override, const std::string& argv0);

/// SIGINT / SIGTERM set this flag; loops poll it.
const std::atomic<bool>& stop_requested();
void install_signal_handlers();

/// spdlog on stderr, pattern "[name] level: message".
void setup_logging(const std::string& name);

/// Wall clock (services may read it; libraries may not).
double wall_s();

transport::ParticipantSettings participant_settings(const Mission& m, const std::string& name);

/// Publishes StepDone{name, step}.
class StepReporter {
 public:
  StepReporter(transport::Participant& p, std::string name);
  void done(std::int64_t step);

 private:
  transport::Writer<msg::StepDonePubSubType> writer_;
  std::string name_;
};

/// Reads clock ticks; while no tick has arrived it announces readiness (StepDone
/// step -1) every 100 ms.
class TickSource {
 public:
  TickSource(transport::Participant& p, StepReporter& reporter, transport::WaitLoop& loop);
  /// The next tick after `after_step`, or nullopt on shutdown (signal) or when the
  /// clock has been silent for `silence_s` (the mission is over or the clock died).
  std::optional<msg::ClockTick> next(std::int64_t after_step, double silence_s);

 private:
  transport::Reader<msg::ClockTickPubSubType> reader_;
  StepReporter& reporter_;
  transport::WaitLoop& loop_;
  std::vector<msg::ClockTick> pending_;
  bool started_ = false;
  double first_seen_ = -1.0;  ///< wall time the first tick arrived (before starting)
};

// Conversions (exact: doubles are carried unchanged).
estimation::TelemetrySample to_sample(const msg::TrackerTelemetry& m);
msg::TrackerTelemetry to_message(const estimation::TelemetrySample& s, std::int64_t step);

}  // namespace uavrelay::services
