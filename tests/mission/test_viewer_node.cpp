// The live view's step assembly (mission::ViewAssembler) and loop (mission::ViewerNode):
// steps drawn once, in order, whole or once nothing more can come for them, never on a
// wall-clock wait.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "uavrelay/mission/viewer_node.hpp"

using namespace uavrelay;
using namespace uavrelay::mission;

namespace {

ViewerSettings two_trackers(std::size_t relays = 1) {
  ViewerSettings s;
  s.roster = {1, 2};
  s.relays = relays;
  s.range_m = 1000.0;
  s.step_s = 2.0;
  s.uncertainty_k_s = 10.0;
  return s;
}

RelayStateIn state(std::int64_t step, double x_m, std::uint32_t estimates = 2) {
  return RelayStateIn{"relay", step, {{x_m, 0.0}, 0.0, 10.0}, estimates, {}, {}};
}
EstimateIn estimate(std::int64_t step, UavId id, double x_m, double v_mps = 1.0) {
  return EstimateIn{"relay", step, id, {x_m, 50.0}, true, 0.5, {v_mps, 0.0}};
}
TruthIn truth(std::int64_t step, UavId id, double x_m) { return TruthIn{id, step, {x_m, 0.0}}; }

ViewPresence everyone(std::size_t relays = 1, int clock = 1) {
  return {std::vector<int>(2, 1), std::vector<int>(relays, 1), std::vector<int>(relays, 1), clock};
}

void offer_whole(ViewAssembler& a, std::int64_t step) {
  a.offer(0, state(step, 100.0 * static_cast<double>(step)));
  a.offer(0, estimate(step, 1, 10.0));
  a.offer(0, estimate(step, 2, 20.0));
  a.offer(truth(step, 1, 11.0));
  a.offer(truth(step, 2, 21.0));
}

}  // namespace

TEST_CASE("view: a whole step is drawn at once, in order: a later whole step waits for an earlier one begun", "[mission][viewer]") {
  ViewAssembler a(two_trackers());
  a.presence(everyone());
  a.offer(truth(0, 1, 11.0));
  offer_whole(a, 1);
  CHECK(a.ready().empty());  // step 0 first
  offer_whole(a, 0);
  const auto drawn = a.ready();
  REQUIRE(drawn.size() == 2);
  CHECK(drawn[0].step == 0);
  CHECK(drawn[1].step == 1);
  CHECK(drawn[1].row.relay.position_m.x() == 100.0);
  CHECK(drawn[1].row.truth_m[1].x() == 21.0);
  CHECK(drawn[1].row.estimate_m[0].x() == 10.0);
  CHECK(drawn[1].row.estimate_radius_m[0] == Approx(10.0));  // k |v| = 10 s x 1 m/s
  CHECK(drawn[1].truth_known == std::vector<bool>{true, true});
  CHECK(drawn[1].relay_alive);
  CHECK(a.shown() == 1);
  CHECK_FALSE(a.pending());
  a.offer(truth(1, 1, 99.0));  // late: already drawn, never drawn again
  CHECK(a.ready().empty());
}

TEST_CASE("view: a step lacking a truth waits while its tracker's writer lives, and is drawn at the estimate once it left", "[mission][viewer]") {
  ViewAssembler a(two_trackers());
  a.presence(everyone());
  a.offer(0, state(0, 0.0));
  a.offer(0, estimate(0, 1, 10.0));
  a.offer(0, estimate(0, 2, 20.0));
  a.offer(truth(0, 1, 11.0));
  CHECK(a.ready().empty());  // tracker 2's writer is still there: its truth may come
  a.presence({{1, 0}, {1}, {1}, 1});  // tracker 2 left
  const auto drawn = a.ready();
  REQUIRE(drawn.size() == 1);
  CHECK(drawn[0].truth_known == std::vector<bool>{true, false});
  CHECK(drawn[0].row.truth_m[1].x() == 20.0);  // where the relay's estimate has it
}

TEST_CASE("view: a step still missing a part is passed once a relay state three steps newer came", "[mission][viewer]") {
  ViewAssembler a(two_trackers());
  a.presence(everyone());
  a.offer(0, state(0, 0.0));
  a.offer(0, estimate(0, 1, 10.0));  // tracker 2's estimate never comes
  a.offer(truth(0, 1, 11.0));
  a.offer(truth(0, 2, 21.0));
  a.offer(0, state(2, 200.0));
  CHECK(a.ready().empty());  // two steps newer: not yet
  a.offer(0, state(3, 300.0));
  const auto drawn = a.ready();
  REQUIRE(drawn.size() == 1);  // step 0 passed; steps 2 and 3 are not whole, step 1 never came
  CHECK(drawn[0].step == 0);
  CHECK(std::isnan(drawn[0].row.estimate_m[1].x()));
}

TEST_CASE("view: a view that joined late drops the steps older than any relay state (nowhere to draw the relay)", "[mission][viewer]") {
  ViewAssembler a(two_trackers());
  a.presence(everyone());
  a.offer(truth(5, 1, 1.0));
  a.offer(truth(5, 2, 2.0));
  offer_whole(a, 9);
  a.presence(everyone());  // relay state 9 is four steps newer than step 5
  const auto drawn = a.ready();
  REQUIRE(drawn.size() == 1);
  CHECK(drawn[0].step == 9);
}

TEST_CASE("view: two relays, relay 1 silent: its writer gone, the step is drawn with relay 2's estimates and relay 1 dead", "[mission][viewer]") {
  ViewAssembler a(two_trackers(2));
  a.presence(everyone(2));
  RelayStateIn s2 = state(0, 500.0);
  s2.relay = "relay2";
  a.offer(1, s2);
  a.offer(1, estimate(0, 1, 12.0));
  a.offer(1, estimate(0, 2, 22.0));
  a.offer(truth(0, 1, 11.0));
  a.offer(truth(0, 2, 21.0));
  CHECK(a.ready().empty());  // relay 1's writer lives
  a.presence({{1, 1}, {0, 1}, {0, 1}, 1});
  const auto drawn = a.ready();
  REQUIRE(drawn.size() == 1);
  CHECK_FALSE(drawn[0].relay_alive);
  CHECK(drawn[0].row.estimate_m[0].x() == 12.0);  // the lead is relay 2
  REQUIRE(drawn[0].row.relay_alive.size() == 2);
  CHECK(drawn[0].row.relay_alive == std::vector<bool>{false, true});
}

namespace {

// Scripted ports: one batch of samples per take, then the clock's last tick.
struct ScriptedPorts final : ViewerPorts {
  std::vector<std::pair<ViewPresence, ViewerInput>> batches;
  std::size_t next = 0;
  bool stop_after_batches = false;
  std::vector<ViewStep> shown;
  std::vector<std::string> lines;
  int waits = 0;
  bool stop_requested() override { return stop_after_batches && next >= batches.size(); }
  void wait(double) override { ++waits; }
  void take(ViewPresence& p, ViewerInput& in) override {
    if (next < batches.size()) {
      p = batches[next].first;
      in = batches[next].second;
      ++next;
    }
  }
  void show(const ViewStep& s) override { shown.push_back(s); }
  long clients() override { return 3; }
  void say(Level, const std::string& line) override { lines.push_back(line); }
};

ViewerInput whole(std::int64_t step) {
  ViewerInput in;
  in.states.emplace_back(0, state(step, 0.0));
  in.estimates.emplace_back(0, estimate(step, 1, 1.0));
  in.estimates.emplace_back(0, estimate(step, 2, 2.0));
  in.truth = {truth(step, 1, 1.0), truth(step, 2, 2.0)};
  return in;
}

}  // namespace

TEST_CASE("viewer node: --exit-after-mission ends once the last tick's step is shown, with a progress line at the first step and per N steps", "[mission][viewer]") {
  ScriptedPorts ports;
  for (int k = 0; k < 4; ++k) ports.batches.emplace_back(everyone(), whole(k));
  ports.batches[3].second.last_step = 3;
  ViewerSettings s = two_trackers();
  s.exit_after_mission = true;
  s.progress_every = 2;
  ViewerNode node(ports, s);
  CHECK(node.run());
  CHECK(ports.shown.size() == 4);
  CHECK(ports.next == 4);  // ended at once, not on a later take
  CHECK(node.scenes() == 4);
  CHECK(ports.lines == std::vector<std::string>{"step 0 shown (1 scenes, 3 clients so far)", "step 1 shown (2 scenes, 3 clients so far)", "step 3 shown (4 scenes, 3 clients so far)"});
}

TEST_CASE("viewer node: without --exit-after-mission it serves on after the last step until stopped, and returns a stop", "[mission][viewer]") {
  ScriptedPorts ports;
  ports.batches.emplace_back(everyone(), whole(0));
  ports.batches[0].second.last_step = 0;
  ports.batches.emplace_back(everyone(1, 0), ViewerInput{});  // the clock left
  ports.stop_after_batches = true;
  ViewerNode node(ports, two_trackers());
  CHECK_FALSE(node.run());
  CHECK(ports.shown.size() == 1);
  CHECK(ports.waits == 2);
}

TEST_CASE("viewer node: the clock gone and nothing left to draw ends a view that never saw the last tick", "[mission][viewer]") {
  ScriptedPorts ports;
  ports.batches.emplace_back(everyone(), whole(0));
  ports.batches.emplace_back(everyone(1, 0), ViewerInput{});
  ViewerSettings s = two_trackers();
  s.exit_after_mission = true;
  ViewerNode node(ports, s);
  CHECK(node.run());
  CHECK(node.shown() == 0);
  CHECK(ports.next == 2);
}

TEST_CASE("view: each step carries each relay's newest plan made at that step or before, and never waits for one", "[mission][viewer]") {
  ViewAssembler a(two_trackers());
  a.presence(everyone());
  offer_whole(a, 0);
  const auto first = a.ready();
  REQUIRE(first.size() == 1);  // drawn whole without any plan
  REQUIRE(first[0].plans.size() == 1);
  CHECK_FALSE(first[0].plans[0].has_value());
  a.offer(PlanIn{0, 1, {{10.0, 0.0}, {20.0, 0.0}}});
  a.offer(PlanIn{0, 3, {{30.0, 0.0}}});  // a plan newer than the step drawn next is not its
  offer_whole(a, 1);
  offer_whole(a, 2);
  const auto next = a.ready();
  REQUIRE(next.size() == 2);
  REQUIRE(next[0].plans[0].has_value());
  CHECK(next[0].plans[0]->step == 1);
  CHECK(next[0].plans[0]->positions_m.size() == 2);
  CHECK(next[1].plans[0]->step == 1);  // step 2: still the plan of step 1
  offer_whole(a, 3);
  const auto third = a.ready();
  REQUIRE(third.size() == 1);
  CHECK(third[0].plans[0]->step == 3);
}
