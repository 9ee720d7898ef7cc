#pragma once
// The radio's Fast DDS wiring: mission::RadioNode's ports over the relays' state
// readers and a decision writer per relay (rt/sim/radio; rt/sim/radio/relay<k> for
// relay k of several).
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "../common/follower.hpp"
#include "uavrelay/cli/cli.hpp"
#include "uavrelay/mission/radio_node.hpp"
#include "uavrelay/radio/radio.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay_msgs/msg/RadioDeliveryPubSubTypes.h"

namespace uavrelay::services {

class DdsRadioPorts final : public mission::RadioPorts {
 public:
  Follower& follower;
  std::vector<transport::Reader<msg::RelayStatePubSubType>>& relay_states;   ///< per relay, relay 1 first
  std::vector<transport::Writer<msg::RadioDeliveryPubSubType>>& decisions;  ///< per relay
  std::string model;
  DdsRadioPorts(Follower& f, std::vector<transport::Reader<msg::RelayStatePubSubType>>& r,
                std::vector<transport::Writer<msg::RadioDeliveryPubSubType>>& w, std::string kind)
      : follower(f), relay_states(r), decisions(w), model(std::move(kind)) {}
  double now_s() override { return wall_s(); }
  bool stop_requested() override { return services::stop_requested().load(); }
  void take_relay_states(std::vector<mission::RadioRelayStateIn>& out) override {
    follower.ticks.drain();
    for (std::size_t k = 0; k < relay_states.size(); ++k) {
      std::vector<msg::RelayState> got;
      relay_states[k].take(got);
      for (const auto& s : got) out.push_back({k, s.step(), radio::Vec2(s.position_m()[0], s.position_m()[1])});
    }
  }
  void wait(double max_s) override { follower.wait(max_s, 1); }
  bool relay_writer_alive(std::size_t relay) override { return relay_states.at(relay).alive_writers() > 0; }
  bool publish(const mission::RadioDecisionOut& d) override {
    msg::RadioDelivery out;
    stamp_step(out, d.t_s, d.step);
    out.model(model);
    out.uav_ids(d.uav_ids);
    for (const auto& x : d.deliveries) {
      out.delivered().push_back(x.delivered);
      out.hops().push_back(x.hops);
      out.delay_steps().push_back(x.delay_steps);
    }
    return decisions.at(d.relay).write(out);
  }
  void say(Level level, const std::string& line) override { log_at(level, line); }
};

/// A mission the radio flies in: a simulated radio (a usage error, status 2, otherwise).
inline void require_radio_mission(const Mission& m) {
  if (m.run.radio.kind == radio::RadioKind::kIdeal) {
    throw cli::UsageError("the mission's radio is ideal (network.radio.model): every sample arrives, there is nothing to "
                          "decide; uavrelay-launch starts this process only for disk and fading");
  }
}

/// The radio process: its participant, the relays' state readers and decision writers,
/// the follower's skeleton and mission::RadioNode over them.
class DdsRadio {
 public:
  explicit DdsRadio(const Mission& m)
      : model_(m.run.radio), p_(join_mission(m, "radio")), relays_(sim::relay_names(m.run.fleet.relays)),
        decisions_(writers(*p_, m, relays_)), relay_states_(readers(*p_, m, relays_)),
        follower_(*p_, m, "radio", Role::kRadio), ports_(follower_, relay_states_, decisions_, std::string(radio::to_string(m.run.radio.kind))),
        // A relay silent this long at one step is deciding from its newest known state (the
        // clock goes on without a lost relay; so does the radio, and says so).
        node_(ports_, model_, m.trajectory, m.timings().radio_waits_for_relay_s, state_topics(m, relays_), m.run.fleet.dies_at_step,
              !m.lockstep()) {
    for (auto& r : relay_states_) {
      follower_.loop.attach(r);
      follower_.startup.need(r, 1);
    }
    for (auto& w : decisions_) {
      follower_.startup.need(w, 1);
      follower_.observers.watch(w);
    }
    follower_.watch_start();
    // Every relay must read its decisions from step 0 on.
    follower_.ticks.ready_when([this] {
      return std::all_of(decisions_.begin(), decisions_.end(), [](const auto& w) { return w.matched() > 0; });
    });
  }
  /// The mission: a decision per tick; the status (folded with the radio's stale steps).
  int run() {
    using End = mission::RadioNode::StepEnd;
    int status = follower_.follow(true, true, [this] { return node_.idle(); }, [this](const mission::Tick& tick) -> std::optional<int> {
      switch (node_.step(tick)) {
        case End::kDone: return std::nullopt;
        case End::kSignalled: return signal_exit();
        case End::kNoRelayState: return cli::kExitAborted;  // (not an internal error)
        case End::kRefused: return cli::kExitFailure;
      }
      return cli::kExitFailure;
    });
    status = node_.fold(status);
    spdlog::info("{}", node_.summary(status));
    return follower_.finish(status, "decisions");
  }

 private:
  static std::vector<transport::Writer<msg::RadioDeliveryPubSubType>> writers(transport::Participant& p, const Mission& m,
                                                                            const std::vector<std::string>& relays) {
    std::vector<transport::Writer<msg::RadioDeliveryPubSubType>> out;
    for (const auto& r : relays) out.push_back(p.writer<msg::RadioDeliveryPubSubType>(m.topics.radio(r), transport::kRadioQos));
    return out;
  }
  static std::vector<transport::Reader<msg::RelayStatePubSubType>> readers(transport::Participant& p, const Mission& m,
                                                                         const std::vector<std::string>& relays) {
    std::vector<transport::Reader<msg::RelayStatePubSubType>> out;
    for (const auto& r : relays) out.push_back(p.reader<msg::RelayStatePubSubType>(m.topics.relay_state(r), transport::kRelayStateQos));
    return out;
  }
  static std::vector<std::string> state_topics(const Mission& m, const std::vector<std::string>& relays) {
    std::vector<std::string> out;
    for (const auto& r : relays) out.push_back(m.topics.relay_state(r));
    return out;
  }
  const radio::Radio model_;
  std::unique_ptr<transport::Participant> p_;
  std::vector<std::string> relays_;
  std::vector<transport::Writer<msg::RadioDeliveryPubSubType>> decisions_;
  std::vector<transport::Reader<msg::RelayStatePubSubType>> relay_states_;
  Follower follower_;
  DdsRadioPorts ports_;
  mission::RadioNode node_;
};

}  // namespace uavrelay::services
