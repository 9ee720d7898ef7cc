#include <catch2/catch.hpp>

#include <algorithm>

#include "mission_fixture.hpp"
#include "uavrelay/mission/radio_node.hpp"

using uavrelay::mission::RadioRelayTrack;

TEST_CASE("radio: step k is decided from the relay's state of k - 1, else the newest known (counted), else nothing",
          "[mission]") {
  RadioRelayTrack t;
  REQUIRE(t.ready(0));
  REQUIRE(t.basis(0)->relay_m == RadioRelayTrack::Vec2::Zero());
  REQUIRE_FALSE(t.ready(1));
  REQUIRE_FALSE(t.basis(1));  // no relay state at all: the mission cannot go on
  t.on_relay_state(0, {10.0, 20.0});
  REQUIRE(t.ready(1));
  const auto b1 = t.basis(1);
  REQUIRE((b1 && !b1->stale && b1->from_step == 0 && b1->relay_m == RadioRelayTrack::Vec2(10.0, 20.0)));
  // Step 2's wait ran out without the state of step 1: the newest known, stale.
  REQUIRE_FALSE(t.ready(2));
  const auto b2 = t.basis(2);
  REQUIRE((b2 && b2->stale && b2->from_step == 0));
  REQUIRE(t.stale_steps() == 1);
  // Late states still count for later steps; only the last 64 are kept.
  for (int k = 1; k <= 100; ++k) t.on_relay_state(k, {static_cast<double>(k), 0.0});
  REQUIRE(t.basis(101)->relay_m.x() == 100.0);
  REQUIRE(t.ready(40));   // state 39 kept
  REQUIRE_FALSE(t.ready(30));  // state 29 dropped (older than 64 steps)
  REQUIRE(t.stale_steps() == 1);
}

// The radio's loop over in-memory ports and simulated time (issue #35, item 4): in
// lockstep step k waits for the relay's state of k - 1 (a missing one costs the wait
// and makes the mission incomplete); in real time each step is decided as its tick
// arrives, from the newest state, without a wait, and an older state is an event.
namespace {

using namespace uavrelay;
using namespace uavrelay::mission;

class FakeRadioPorts final : public RadioPorts {
 public:
  double t_s = 50.0;
  std::vector<RadioRelayStateIn> states;
  std::vector<RadioDecisionOut> published;
  std::vector<std::string> lines;
  double now_s() override { return t_s; }
  bool stop_requested() override { return false; }
  void take_relay_states(std::vector<RadioRelayStateIn>& out) override {
    out.insert(out.end(), states.begin(), states.end());
    states.clear();
  }
  void wait(double max_s) override { t_s += max_s; }
  bool publish(const RadioDecisionOut& d) override {
    published.push_back(d);
    return true;
  }
  void say(Level, const std::string& line) override { lines.push_back(line); }
  [[nodiscard]] bool said(const std::string& part) const {
    return std::any_of(lines.begin(), lines.end(), [&](const auto& l) { return l.find(part) != std::string::npos; });
  }
};

Tick radio_tick(std::int64_t k, double step_s) { return {k, static_cast<double>(k) * step_s, false, 1, 0}; }

}  // namespace

TEST_CASE("radio node: real time decides each tick at once from the newest relay state, lockstep waits for k - 1's",
          "[mission][radio]") {
  const auto truth = test::short_scenario(8);
  // A disk whose links depend on where the relay is: R 60 km, the relay either among the
  // trackers or 500 km away (then nobody is delivered).
  const radio::Radio model({radio::RadioKind::kDisk, 60000.0, 0.0, 0, 2.52, 4.0});
  const double wait_s = 6.0;
  const RadioRelayTrack::Vec2 near_m = truth.positions_at(0).front(), far_m(5.0e5, 5.0e5);
  const auto expected = [&](std::int64_t k, const RadioRelayTrack::Vec2& relay) {
    const std::vector<std::optional<radio::Vec2>> before{relay};
    return radio::step_deliveries_to_relays(model, k, before, truth.positions_at(static_cast<std::size_t>(k))).front();
  };
  const auto same = [](const std::vector<radio::Delivery>& a, const std::vector<radio::Delivery>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].delivered != b[i].delivered || a[i].hops != b[i].hops || a[i].delay_steps != b[i].delay_steps) return false;
    }
    return true;
  };
  REQUIRE_FALSE(same(expected(2, near_m), expected(2, far_m)));  // (the relay's position decides)

  SECTION("real time") {
    FakeRadioPorts ports;
    RadioNode node(ports, model, truth, wait_s, {"rt/relay/state"}, {}, true);
    REQUIRE(node.step(radio_tick(0, truth.step_s)) == RadioNode::StepEnd::kDone);
    ports.states = {RadioRelayStateIn{0, 0, near_m}};
    REQUIRE(node.step(radio_tick(1, truth.step_s)) == RadioNode::StepEnd::kDone);
    // Step 2's tick: the state of step 1 has not come; decided at once from step 0's.
    REQUIRE(node.step(radio_tick(2, truth.step_s)) == RadioNode::StepEnd::kDone);
    CHECK(ports.t_s == 50.0);  // nobody was waited for
    REQUIRE(ports.published.size() == 3);
    CHECK(same(ports.published[2].deliveries, expected(2, near_m)));
    CHECK(node.stale_steps() == 1);
    CHECK(ports.said("step 2: rt/relay/state's state of step 1 not here at the tick: deciding from its state of step 0 (real time: an event, #1)"));
    // The late state of step 1 (far away) and step 2's: step 3 is decided from step 2's.
    ports.states = {RadioRelayStateIn{0, 1, far_m}, RadioRelayStateIn{0, 2, far_m}};
    REQUIRE(node.step(radio_tick(3, truth.step_s)) == RadioNode::StepEnd::kDone);
    CHECK(same(ports.published[3].deliveries, expected(3, far_m)));
    CHECK(node.stale_steps() == 1);
    CHECK(node.fold(0) == 0);  // real time: an event, the mission complete
    CHECK(node.summary(0).find("1 steps decided from an older relay state (real time:") != std::string::npos);
  }
  SECTION("lockstep") {
    FakeRadioPorts ports;
    RadioNode node(ports, model, truth, wait_s, {"rt/relay/state"});
    REQUIRE(node.step(radio_tick(0, truth.step_s)) == RadioNode::StepEnd::kDone);
    ports.states = {RadioRelayStateIn{0, 0, near_m}};
    REQUIRE(node.step(radio_tick(1, truth.step_s)) == RadioNode::StepEnd::kDone);
    CHECK(ports.t_s == 50.0);
    REQUIRE(node.step(radio_tick(2, truth.step_s)) == RadioNode::StepEnd::kDone);
    CHECK(ports.t_s - 50.0 >= wait_s);  // waited for the state of step 1
    CHECK(same(ports.published[2].deliveries, expected(2, near_m)));
    CHECK(node.fold(0) == 3);  // not the run's radio: incomplete
  }
  SECTION("real time without any relay state waits the radio's wait, then aborts") {
    FakeRadioPorts ports;
    RadioNode node(ports, model, truth, wait_s, {"rt/relay/state"}, {}, true);
    REQUIRE(node.step(radio_tick(0, truth.step_s)) == RadioNode::StepEnd::kDone);
    CHECK(node.step(radio_tick(1, truth.step_s)) == RadioNode::StepEnd::kNoRelayState);
    CHECK(ports.t_s - 50.0 >= wait_s);
    CHECK(ports.said("step 1: no relay state heard at all within 6 s (rt/relay/state): aborting"));
  }
}
