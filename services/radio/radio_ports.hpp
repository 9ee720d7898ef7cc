#pragma once
// The radio's Fast DDS wiring: mission::RadioNode's ports over the relay-state reader
// and the decision writer.
#include <string>
#include <utility>
#include <vector>

#include "../common/follower.hpp"
#include "uavrelay/mission/radio_node.hpp"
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

}  // namespace uavrelay::services
