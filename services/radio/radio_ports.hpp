#pragma once
// The radio's Fast DDS wiring: mission::RadioNode's ports over the relay-state reader
// and the decision writer.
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
  transport::Reader<msg::RelayStatePubSubType>& relay_state;
  transport::Writer<msg::RadioDeliveryPubSubType>& decisions;
  std::string model;
  DdsRadioPorts(Follower& f, transport::Reader<msg::RelayStatePubSubType>& r, transport::Writer<msg::RadioDeliveryPubSubType>& w, std::string kind)
      : follower(f), relay_state(r), decisions(w), model(std::move(kind)) {}
  double now_s() override { return wall_s(); }
  bool stop_requested() override { return services::stop_requested().load(); }
  void take_relay_states(std::vector<std::pair<std::int64_t, radio::Vec2>>& out) override {
    follower.ticks.drain();
    std::vector<msg::RelayState> got;
    relay_state.take(got);
    for (const auto& s : got) out.emplace_back(s.step(), radio::Vec2(s.position_m()[0], s.position_m()[1]));
  }
  void wait(double max_s) override { follower.wait(max_s, 1); }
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
    return decisions.write(out);
  }
  void say(Level level, const std::string& line) override { log_at(level, line); }
};

/// A mission the radio flies in: a simulated radio, lockstep (usage errors, status 2).
inline void require_radio_mission(const Mission& m) {
  if (m.run.radio.kind == radio::RadioKind::kIdeal) {
    throw cli::UsageError("the mission's radio is ideal (network.radio.model): every sample arrives, there is nothing to "
                          "decide; uavrelay-launch starts this process only for disk and fading");
  }
  if (!m.lockstep()) throw cli::UsageError("the simulated radio runs in lockstep missions only");  // (the loader refuses first)
}

/// The radio process: its participant, the relay-state reader and decision writer, the
/// follower's skeleton and mission::RadioNode over them.
class DdsRadio {
 public:
  explicit DdsRadio(const Mission& m)
      : model_(m.run.radio), p_(join_mission(m, "radio")),
        decisions_(p_->writer<msg::RadioDeliveryPubSubType>(m.topics.radio(), transport::kRadioQos)),
        relay_state_(p_->reader<msg::RelayStatePubSubType>(m.topics.relay_state(), transport::kRelayStateQos)),
        follower_(*p_, m, "radio", Role::kRadio), ports_(follower_, relay_state_, decisions_, std::string(radio::to_string(m.run.radio.kind))),
        // A relay silent this long at one step is deciding from its newest known state (the
        // clock goes on without a lost relay; so does the radio, and says so).
        node_(ports_, model_, m.trajectory, m.timings().radio_waits_for_relay_s,
              m.topics.relay_state(sim::relay_namespace(1, m.run.fleet.relays))) {
    follower_.loop.attach(relay_state_);
    follower_.startup.need(decisions_, 1);
    follower_.startup.need(relay_state_, 1);
    follower_.watch_start();
    follower_.observers.watch(decisions_);
    // The relay must read the decisions from step 0 on.
    follower_.ticks.ready_when([this] { return decisions_.matched() > 0; });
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
  const radio::Radio model_;
  std::unique_ptr<transport::Participant> p_;
  transport::Writer<msg::RadioDeliveryPubSubType> decisions_;
  transport::Reader<msg::RelayStatePubSubType> relay_state_;
  Follower follower_;
  DdsRadioPorts ports_;
  mission::RadioNode node_;
};

}  // namespace uavrelay::services
