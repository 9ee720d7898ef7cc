#pragma once
// The recorder's Fast DDS wiring: mission::RecorderNode's ports over the truth, relay
// state, estimate and plan readers (and, with --mcap, the telemetry and radio readers
// whose samples are only recorded), the trace file and the MCAP recordings, which are
// dated by the mission's start that the clock's ticks carry.
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../common/follower.hpp"
#include "../common/mcap_recording.hpp"
#include "uavrelay/mission/recorder_node.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/viewing/scene.hpp"
#include "uavrelay_msgs/msg/RadioDeliveryPubSubTypes.h"

namespace uavrelay::services {

class DdsRecorderPorts final : public mission::RecorderPorts {
 public:
  DdsRecorderPorts(transport::Participant& p, const Mission& m, Follower& follower, DurableFile& trace, McapRecording* mcap,
                   ViewerRecording* viewer)
      : m_(m), follower_(follower), trace_(trace), mcap_(mcap), viewer_(viewer), relays_(sim::relay_names(m.run.fleet.relays)),
        relay_in_(relay_readers(p, m, follower.loop)) {  // per relay, the collector's order
    for (auto id : m.trajectory.ids) {
      truth_.push_back(p.reader<msg::SimTruthPubSubType>(m.topics.truth(id), transport::kTelemetryQos));
      follower.loop.attach(truth_.back());
    }
    if (mcap_) {  // only for the recording
      for (auto id : m.trajectory.ids) {
        telemetry_.push_back(p.reader<msg::TrackerTelemetryPubSubType>(m.topics.telemetry(id), transport::kTelemetryQos));
        follower.loop.attach(telemetry_.back());
      }
      if (m.run.radio.kind != radio::RadioKind::kIdeal) {  // the simulated radio's decisions too
        for (const auto& relay : relays_) {  // (one topic per relay: rt/sim/radio, or rt/sim/radio/relay<k>)
          radio_.push_back(p.reader<msg::RadioDeliveryPubSubType>(m.topics.radio(relay), transport::kRadioQos));
          follower.loop.attach(radio_.back());
        }
      }
    }
    // Secure missions: every tracker's truth and the relay's outputs (besides the ticks
    // and reports) must match before the start, or this process rejoins.
    for (auto& t : truth_) follower.startup.need(t, 1);
    for (auto& r : relay_in_) {
      follower.startup.need(r.state, 1);
      follower.startup.need(r.estimates, 1);
      follower.startup.need(r.plans, 1);
    }
    follower.watch_start();
  }

  double now_s() override { return wall_s(); }
  bool stop_requested() override { return services::stop_requested().load(); }
  int stop_status() override { return signal_exit(); }
  std::int64_t newest_tick() override {
    follower_.ticks.drain();
    date_recordings();
    return follower_.ticks.follower().newest_step();
  }
  void wait(double max_s, std::size_t awaiting) override {
    follower_.wait(max_s, awaiting);
  }
  void say(Level level, const std::string& line) override { log_at(level, line); }
  void take(mission::RecorderInput& in) override;
  void write_row(const sim::TraceRow& r) override {
    date_recordings();
    std::ostringstream line;
    sim::write_trace_row(line, r);
    trace_.write_line(line.str());
    if (viewer_) viewer_->step(viewing::step_view(r, m_.trajectory.ids, m_.config.range_m));
    if (mcap_) {
      mcap_->step_done(r.step);
      viewer_->step_done(r.step);
    }
    (void)follower_.observers.wait_acked(r.step);  // declared observers: the last report acknowledged (stopped: the loop ends next)
    follower_.reporter.done(r.step);
  }

 private:
  // The recordings are dated by the mission's start, which the clock's ticks carry.
  void date_recordings() {
    const auto& first = follower_.ticks.first_tick();
    if (!mcap_ || mcap_->dated() || !first) return;
    const auto start = static_cast<std::uint64_t>(std::max<std::int64_t>(first->start_utc_ns, 1));
    mcap_->start_at(start);
    viewer_->start_at(start);
    spdlog::info("recordings dated from the mission's start, {}", mcap::format_utc(start));
  }

  const Mission& m_;
  Follower& follower_;
  DurableFile& trace_;
  McapRecording* mcap_;
  ViewerRecording* viewer_;
  std::vector<std::string> relays_;
  std::vector<RelayReaders> relay_in_;
  std::vector<transport::Reader<msg::SimTruthPubSubType>> truth_;
  std::vector<transport::Reader<msg::TrackerTelemetryPubSubType>> telemetry_;
  std::vector<transport::Reader<msg::RadioDeliveryPubSubType>> radio_;  ///< per relay, relays_' order
};

inline void DdsRecorderPorts::take(mission::RecorderInput& in) {
  const auto& roster = m_.trajectory.ids;
  for (std::size_t i = 0; i < truth_.size(); ++i) {
    std::vector<msg::SimTruth> got;
    truth_[i].take(got);
    for (const auto& g : got) {
      in.truth.push_back(to_truth_in(g));
      if (mcap_) mcap_->record<msg::SimTruthPubSubType>(m_.topics.truth(roster[i]), g, g.t_s());
    }
  }
  for (std::size_t i = 0; i < telemetry_.size(); ++i) {
    std::vector<msg::TrackerTelemetry> got;
    telemetry_[i].take(got);
    for (const auto& g : got) mcap_->record<msg::TrackerTelemetryPubSubType>(m_.topics.telemetry(roster[i]), g, g.t_s());
  }
  for (std::size_t k = 0; k < radio_.size(); ++k) {
    std::vector<msg::RadioDelivery> got;
    radio_[k].take(got);
    for (const auto& g : got) mcap_->record<msg::RadioDeliveryPubSubType>(m_.topics.radio(relays_[k]), g, g.t_s());
  }
  for (std::size_t k = 0; k < relays_.size(); ++k) {
    const std::string& name = relays_[k];
    std::vector<msg::RelayState> st;
    relay_in_[k].state.take(st);
    for (const auto& x : st) {
      if (mcap_) mcap_->record<msg::RelayStatePubSubType>(m_.topics.relay_state(name), x, x.t_s());
      in.states.push_back(to_state_in(name, x));
    }
    std::vector<msg::TrackerEstimate> es;
    relay_in_[k].estimates.take(es);
    for (const auto& e : es) {
      if (mcap_) mcap_->record<msg::TrackerEstimatePubSubType>(m_.topics.relay_estimates(name), e, e.t_s());
      in.estimates.push_back(to_estimate_in(name, e));
    }
    std::vector<msg::RelayPlan> pl;
    relay_in_[k].plans.take(pl);
    for (const auto& x : pl) {
      in.plans.push_back({k, x.step(), x.compute_ms()});
      if (mcap_) mcap_->record<msg::RelayPlanPubSubType>(m_.topics.relay_plan(name), x, x.t_s());
    }
  }
}

}  // namespace uavrelay::services
