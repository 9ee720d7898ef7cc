// The mission protocol, deterministically: a fake clock (plain doubles passed in)
// and no transport. Every fault of the distributed mission has a case here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "uavrelay/mission/airframe.hpp"
#include "uavrelay/mission/barrier.hpp"
#include "uavrelay/mission/collector.hpp"
#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/mission/gate.hpp"
#include "uavrelay/mission/miss_tally.hpp"
#include "uavrelay/mission/plan_exchange.hpp"
#include "uavrelay/mission/protocol.hpp"
#include "uavrelay/mission/ticks.hpp"

using namespace uavrelay;
using namespace uavrelay::mission;

namespace {
Tick tick(std::int64_t k, bool last = false) { return {k, 2.0 * static_cast<double>(k), last}; }
FollowerSettings fast() {
  FollowerSettings f;
  f.clock_lost_after_s = 10.0;
  f.startup_timeout_s = 100.0;
  return f;
}
}  // namespace

TEST_CASE("follower: a fresh start does every step from 0, in order, once", "[mission][ticks]") {
  TickFollower f(fast(), 0.0);
  REQUIRE(f.poll(0.0, false).announce_ready);
  REQUIRE_FALSE(f.poll(0.03, false).announce_ready);  // every ready_period_s (50 ms), not every poll
  REQUIRE(f.poll(0.05, false).announce_ready);
  // The clock's history arrives out of order and repeated (real time x20: two ticks
  // within the join window): step 0 is still the first step done.
  f.offer(tick(1), 1.0);
  f.offer(tick(0), 1.0);
  f.offer(tick(1), 1.0);
  std::vector<std::int64_t> done;
  for (double t = 1.0; t < 1.2; t += 0.01) {
    const auto n = f.poll(t, true);
    if (n.event == FollowerEvent::kTick) done.push_back(n.tick.step);
  }
  f.offer(tick(0), 1.3);  // a repeat of a step done: ignored
  f.offer(tick(2, true), 1.3);
  for (double t = 1.3; t < 1.4; t += 0.01) {
    const auto n = f.poll(t, true);
    if (n.event == FollowerEvent::kTick) done.push_back(n.tick.step);
  }
  REQUIRE(done == std::vector<std::int64_t>{0, 1, 2});
  REQUIRE(f.poll(1.5, true).event == FollowerEvent::kFinished);
}

TEST_CASE("follower: a late joiner starts at the newest tick, a restarted relay never at 0 in its own run, from 0 in another", "[mission][ticks]") {
  TickFollower f(fast(), 0.0);
  for (int k = 300; k <= 303; ++k) f.offer(tick(k), 0.5);
  REQUIRE(f.poll(0.55, true).event == FollowerEvent::kWait);  // still collecting the history
  const auto n = f.poll(0.61, true);
  REQUIRE(n.event == FollowerEvent::kTick);
  REQUIRE(n.tick.step == 303);
  REQUIRE(f.skipped_on_join() == 3);

  // A relay restarting in run 7 (its airframe record's): never at 0 in run 7's ticks ...
  auto s = fast();
  s.restarting_in_run = 7;
  const auto of_run = [](Tick t, std::uint64_t run) {
    t.run_id = run;
    return t;
  };
  TickFollower relay(s, 0.0);
  for (int k = 0; k <= 3; ++k) relay.offer(of_run(tick(k), 7), 0.5);
  REQUIRE(relay.poll(0.55, true).event == FollowerEvent::kWait);
  REQUIRE(relay.poll(0.61, true).tick.step == 3);
  // ... but the ticks of another run are another mission: from its step 0.
  TickFollower other(s, 0.0);
  for (int k = 0; k <= 3; ++k) other.offer(of_run(tick(k), 8), 0.5);
  const auto first = other.poll(0.5, true);
  REQUIRE(first.event == FollowerEvent::kTick);
  REQUIRE(first.tick.step == 0);
  REQUIRE(other.skipped_on_join() == 0);
}

TEST_CASE("follower: a dead clock aborts, a paused process does not mistake its pause for one", "[mission][ticks]") {
  TickFollower f(fast(), 0.0);
  f.offer(tick(0), 0.0);
  REQUIRE(f.poll(0.0, true).event == FollowerEvent::kTick);
  // The clock dies: not alive from t = 1; lost 10 s of our running time later.
  double t = 1.0;
  for (; t < 10.9; t += 0.1) REQUIRE(f.poll(t, false).event == FollowerEvent::kWait);
  REQUIRE(f.poll(11.05, false).event == FollowerEvent::kClockLost);

  // SIGSTOP for 60 s: the first poll after it sees the clock "not alive" (its
  // liveliness lapsed while we were stopped), then ticks arrive again.
  TickFollower g(fast(), 0.0);
  g.offer(tick(0), 0.0);
  REQUIRE(g.poll(0.0, true).event == FollowerEvent::kTick);
  REQUIRE(g.poll(0.1, false).event == FollowerEvent::kWait);
  REQUIRE(g.poll(60.1, false).event == FollowerEvent::kWait);  // the pause does not count
  REQUIRE(g.poll(60.2, false).event == FollowerEvent::kWait);
  g.offer(tick(40), 60.3);
  const auto n = g.poll(60.3, true);
  REQUIRE(n.event == FollowerEvent::kTick);
  REQUIRE(n.tick.step == 40);  // rejoined at the clock's step

  // Liveliness says "not alive" (a starved machine), but ticks keep coming: alive.
  TickFollower h(fast(), 0.0);
  for (int k = 0; k < 40; ++k) {
    h.offer(tick(k), 1.0 * k);
    REQUIRE(h.poll(1.0 * k, false).event == FollowerEvent::kTick);
  }

  TickFollower never(fast(), 0.0);  // no clock at all
  REQUIRE(never.poll(99.0, false).event == FollowerEvent::kWait);
  REQUIRE(never.poll(100.5, false).event == FollowerEvent::kClockLost);
}

TEST_CASE("barrier: lockstep waits for everyone live, loses the silent, aborts without the recorder", "[mission][barrier]") {
  StepBarrier b({{"relay", "recorder", "tracker1", "tracker2"}, {"recorder"}, 6.0});
  b.on_done("relay", -1);
  b.on_done("recorder", -1);
  b.on_done("tracker1", -1);
  b.on_done("someone-else", -1);  // not ours: ignored
  REQUIRE(b.not_ready() == std::vector<std::string>{"tracker2"});
  b.on_done("tracker2", -1);
  REQUIRE(b.not_ready().empty());
  b.ticked(0, 10.0);
  for (const char* p : {"relay", "recorder", "tracker1"}) b.on_done(p, 0);
  REQUIRE(b.poll(12.0) == BarrierState::kWaiting);
  b.on_done("tracker2", 0);
  REQUIRE(b.poll(12.0) == BarrierState::kAdvance);
  // tracker2 dies at step 1: after 6 s the mission goes on without it.
  b.ticked(1, 20.0);
  for (const char* p : {"relay", "recorder", "tracker1"}) b.on_done(p, 1);
  REQUIRE(b.poll(25.9) == BarrierState::kWaiting);
  REQUIRE(b.poll(26.0) == BarrierState::kAdvance);
  auto ev = b.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == BarrierEvent::Kind::kLost);
  REQUIRE(ev[0].name == "tracker2");
  b.ticked(2, 30.0);
  for (const char* p : {"relay", "recorder", "tracker1"}) b.on_done(p, 2);
  REQUIRE(b.poll(30.0) == BarrierState::kAdvance);  // not waited for again
  b.on_done("tracker2", 2);                          // restarted: back
  ev = b.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == BarrierEvent::Kind::kBack);
  REQUIRE(b.ever_lost() == std::set<std::string>{"tracker2"});  // back, but the clock went on without it once
  // The recorder dies: abort.
  b.ticked(3, 40.0);
  for (const char* p : {"relay", "tracker1", "tracker2"}) b.on_done(p, 3);
  REQUIRE(b.poll(46.5) == BarrierState::kAbort);
}

// Real time: the clock ticks every period whatever the reports say, and polls the
// barrier only for the losses. A participant is lost once silent for lost_after_s since
// the first tick it did not report, however many ticks went out since (before, the
// newest ticks' times were the only ones kept, so nobody was ever lost in real time).
TEST_CASE("barrier in real time: a silent tracker is lost after its wait, a silent recorder aborts, ticks going on",
          "[mission][barrier]") {
  StepBarrier b({{"relay", "recorder", "tracker1"}, {"recorder"}, 3.0, 6.0, 3});
  for (const char* p : {"relay", "recorder", "tracker1"}) b.on_done(p, -1);
  const auto run = [&](std::int64_t from, std::int64_t to, std::set<std::string> silent) {
    std::vector<BarrierState> states;
    for (std::int64_t k = from; k <= to; ++k) {  // a tick every 50 ms, reports within it
      const double t = 0.05 * static_cast<double>(k);
      b.ticked(k, t);
      for (const char* p : {"relay", "recorder", "tracker1"}) {
        if (silent.count(p) == 0) b.on_done(p, k, t + 0.01);
      }
      states.push_back(b.poll(t + 0.04));
    }
    return states;
  };
  run(0, 99, {});
  REQUIRE(b.take_events().empty());
  // tracker1 freezes after step 99: lost when 3 s have passed since tick 100 (t = 5 s),
  // i.e. at the poll after tick 160 (t = 8.04), not before; ticks never waited.
  run(100, 159, {"tracker1"});
  REQUIRE(b.take_events().empty());
  run(160, 160, {"tracker1"});
  auto ev = b.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == BarrierEvent::Kind::kLost);
  REQUIRE(ev[0].name == "tracker1");
  REQUIRE(ev[0].step == 100);  // the first step it did not report
  // It thaws and reports the step it is at: back; the clock went on without it once.
  b.on_done("tracker1", 161, 8.06);
  ev = b.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == BarrierEvent::Kind::kBack);
  REQUIRE(b.ever_lost() == std::set<std::string>{"tracker1"});
  // The recorder dies after step 200: the poll after 6 s of its silence aborts.
  run(161, 200, {});
  // (Its first unreported tick, 201, went out at 10.05 s: the poll after tick 320 is at
  // 16.04 s, 5.99 s later; after tick 321, 6.04 s.)
  const auto states = run(201, 330, {"recorder"});
  const auto abort_at = std::find(states.begin(), states.end(), BarrierState::kAbort) - states.begin();
  REQUIRE(abort_at == 321 - 201);

  // A recorder at half the ticks' pace (25 s behind by the end) that reports a new step
  // every other tick is slow, not gone: never lost, however far behind.
  StepBarrier slow({{"relay", "recorder"}, {"recorder"}, 3.0, 6.0, 3});
  slow.on_done("relay", -1, 0.0);
  slow.on_done("recorder", -1, 0.0);
  for (std::int64_t k = 0; k < 1000; ++k) {
    const double t = 0.05 * static_cast<double>(k);
    slow.ticked(k, t);
    slow.on_done("relay", k, t + 0.01);
    slow.on_done("recorder", k / 2, t + 0.01);
    REQUIRE(slow.poll(t + 0.04) != BarrierState::kAbort);
  }
  REQUIRE(slow.take_events().empty());
  REQUIRE(slow.ever_lost().empty());
}

TEST_CASE("barrier: the recorder is waited for longer than a UAV before the mission aborts", "[mission][barrier]") {
  BarrierSettings s{{"relay", "recorder", "tracker1"}, {"recorder"}, 3.0};
  s.infrastructure_lost_after_s = 6.0;
  StepBarrier b(s);
  for (const char* p : {"relay", "recorder", "tracker1"}) b.on_done(p, -1);
  // Step 0: the relay died; the recorder waits for it, late but alive.
  b.ticked(0, 10.0);
  b.on_done("tracker1", 0);
  REQUIRE(b.poll(12.9) == BarrierState::kWaiting);
  REQUIRE(b.poll(13.0) == BarrierState::kWaiting);  // the relay is lost now; the recorder is still waited for
  auto ev = b.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].name == "relay");
  b.on_done("recorder", 0);  // after 4 s: slow, not gone
  REQUIRE(b.poll(14.0) == BarrierState::kAdvance);
  REQUIRE(b.lost() == std::set<std::string>{"relay"});
  // Step 1: the recorder is silent for the whole infrastructure wait: abort.
  b.ticked(1, 20.0);
  b.on_done("tracker1", 1);
  REQUIRE(b.poll(25.9) == BarrierState::kWaiting);
  REQUIRE(b.poll(26.0) == BarrierState::kAbort);
  REQUIRE(b.take_events().back().name == "recorder");
}

TEST_CASE("barrier: a window of 2 lets the next tick out while the step before is finishing", "[mission][barrier]") {
  BarrierSettings s{{"relay", "recorder", "tracker1"}, {"recorder"}, 6.0};
  s.window = 2;
  StepBarrier b(s);
  for (const char* p : {"relay", "recorder", "tracker1"}) b.on_done(p, -1);
  b.ticked(0, 10.0);
  REQUIRE(b.poll(10.0) == BarrierState::kAdvance);  // tick 1 may follow at once
  REQUIRE(b.awaiting() == 0);
  b.ticked(1, 10.1);
  REQUIRE(b.awaiting() == 3);
  REQUIRE(b.poll(10.1) == BarrierState::kWaiting);  // tick 2 needs step 0 done by everyone
  b.on_done("tracker1", 1);                         // (a tracker ahead: done 0 and 1)
  b.on_done("relay", 0);
  REQUIRE(b.awaiting() == 1);  // the clock may sleep until the recorder reports
  REQUIRE(b.poll(11.0) == BarrierState::kWaiting);
  b.on_done("recorder", 0);
  REQUIRE(b.poll(11.0) == BarrierState::kAdvance);
  b.ticked(2, 11.0);
  // The relay stops at step 1: lost 6 s after tick 1 went out (not tick 2), at step 1.
  b.on_done("recorder", 1);
  REQUIRE(b.poll(16.0) == BarrierState::kWaiting);
  REQUIRE(b.poll(16.1) == BarrierState::kAdvance);
  const auto ev = b.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].name == "relay");
  REQUIRE(ev[0].step == 1);
  // Window 1 is the plain barrier: nothing goes out before the last tick's step is done.
  StepBarrier one({{"relay"}, {}, 6.0});
  one.on_done("relay", -1);
  one.ticked(0, 0.0);
  REQUIRE(one.poll(0.0) == BarrierState::kWaiting);
}

namespace {
IncomingSample sample(UavId topic, std::int64_t step, double stamp_s, UavId id = 0) {
  IncomingSample s;
  s.topic_id = topic;
  s.step = step;
  s.sample.id = id == 0 ? topic : id;
  s.sample.stamp_s = stamp_s;
  s.sample.position_m = estimation::Vec3(100.0 * topic, 0.0, 0.0);
  return s;
}
}  // namespace

TEST_CASE("gate: waits for every tracker, loses the silent one, takes it back, fuses in order", "[mission][gate]") {
  GateSettings gs;
  gs.roster = {1, 2, 3};
  gs.wait_s = 1.0;
  TelemetryGate g(gs);
  g.begin_step(0, 0.0, false);
  REQUIRE(g.awaiting() == 3);
  REQUIRE(g.offer(sample(2, 0, 0.0), 0, 0.0) == GateVerdict::kQueued);
  REQUIRE(g.offer(sample(1, 0, 0.0), 0, 0.0) == GateVerdict::kQueued);
  REQUIRE(g.awaiting() == 1);  // the relay may sleep until one more sample arrives
  REQUIRE_FALSE(g.ready(0.5));
  REQUIRE(g.offer(sample(3, 0, 0.0), 0, 0.0) == GateVerdict::kQueued);
  REQUIRE(g.awaiting() == 0);
  REQUIRE(g.ready(0.5));
  std::vector<UavId> order;
  auto heard = g.fuse([&](const IncomingSample& s) {
    order.push_back(s.topic_id);
    return estimation::SampleVerdict::kFused;
  });
  REQUIRE(order == std::vector<UavId>{1, 2, 3});  // roster order, not arrival order
  REQUIRE(heard == std::vector<bool>{true, true, true});
  REQUIRE(g.missed() == std::vector<bool>{false, false, false});
  // Step 1: tracker 3 is silent; after the wait it is lost, not waited for at step 2.
  g.begin_step(1, 10.0, false);
  g.offer(sample(1, 1, 2.0), 1, 2.0);
  g.offer(sample(2, 1, 2.0), 1, 2.0);
  REQUIRE_FALSE(g.ready(10.9));
  REQUIRE(g.ready(11.0));
  auto ev = g.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == GateEvent::Kind::kLostSilent);
  REQUIRE(ev[0].id == 3);
  heard = g.fuse([](const IncomingSample&) { return estimation::SampleVerdict::kFused; });
  REQUIRE(heard == std::vector<bool>{true, true, false});
  REQUIRE(g.missed() == std::vector<bool>{false, false, true});  // its sample of step 1 never came
  REQUIRE(g.lost(3));
  g.begin_step(2, 20.0, false);
  g.offer(sample(1, 2, 4.0), 2, 4.0);
  g.offer(sample(2, 2, 4.0), 2, 4.0);
  REQUIRE(g.awaiting() == 0);  // a lost tracker is not awaited
  REQUIRE(g.ready(20.0));      // at once: 3 is lost
  heard = g.fuse([](const IncomingSample&) { return estimation::SampleVerdict::kFused; });
  REQUIRE(heard == std::vector<bool>{true, true, false});
  REQUIRE(g.missed() == std::vector<bool>{false, false, true});  // not waited for, still missed
  // It comes back with a sample of step 4 (one tick ahead); its step-3 sample never
  // came, and the later one does not stand in for it.
  g.begin_step(3, 30.0, false);
  g.offer(sample(3, 4, 8.0), 3, 6.0);
  ev = g.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == GateEvent::Kind::kBack);
  REQUIRE_FALSE(g.lost(3));
  g.offer(sample(1, 3, 6.0), 3, 6.0);
  g.offer(sample(2, 3, 6.0), 3, 6.0);
  REQUIRE(g.ready(30.0));
  heard = g.fuse([](const IncomingSample&) { return estimation::SampleVerdict::kFused; });
  REQUIRE(heard == std::vector<bool>{true, true, false});
  REQUIRE(g.missed() == std::vector<bool>{false, false, true});
  REQUIRE(g.queued() == 1);  // step 4's, for step 4
}

TEST_CASE("gate: future steps and stamps are refused and never block later genuine samples", "[mission][gate]") {
  GateSettings gs;
  gs.roster = {1, 2};
  gs.wait_s = 1.0;
  gs.future_stamp_tolerance_s = 2.0;
  TelemetryGate g(gs);
  g.begin_step(5, 0.0, false);
  REQUIRE(g.offer(sample(2, 1'000'000'000, 10.0), 5, 10.0) == GateVerdict::kFutureStep);
  REQUIRE(g.offer(sample(2, 7, 14.0), 5, 10.0) == GateVerdict::kFutureStep);
  REQUIRE(g.offer(sample(2, 5, 1.0e9), 5, 10.0) == GateVerdict::kFutureStamp);
  REQUIRE(g.offer(sample(2, 5, 10.0, 3), 5, 10.0) == GateVerdict::kWrongId);
  REQUIRE(g.offer(sample(9, 5, 10.0), 5, 10.0) == GateVerdict::kUnknownTopic);
  // None of the refused ones counts as "heard": tracker 2 is still waited for.
  g.offer(sample(1, 5, 10.0), 5, 10.0);
  REQUIRE_FALSE(g.ready(0.5));
  REQUIRE(g.offer(sample(2, 5, 10.0), 5, 10.0) == GateVerdict::kQueued);
  REQUIRE(g.offer(sample(2, 6, 12.0), 5, 10.0) == GateVerdict::kQueued);  // tick 6 may reach the tracker first
  REQUIRE(g.ready(0.5));
  std::vector<std::int64_t> steps;
  g.fuse([&](const IncomingSample& s) {
    steps.push_back(s.step);
    return estimation::SampleVerdict::kFused;
  });
  REQUIRE(steps == std::vector<std::int64_t>{5, 5});  // step 6 stays queued for step 6
  REQUIRE(g.queued() == 1);
  // Lockstep with a window of 3: a tracker can be 3 ticks ahead of the relay's newest.
  gs.future_step_tolerance = 3;
  gs.future_stamp_tolerance_s = 6.0;
  TelemetryGate w(gs);
  w.begin_step(5, 0.0, false);
  REQUIRE(w.offer(sample(1, 8, 16.0), 5, 10.0) == GateVerdict::kQueued);
  REQUIRE(w.offer(sample(1, 9, 18.0), 5, 10.0) == GateVerdict::kFutureStep);
}

TEST_CASE("gate: a relay that is behind does not wait, the radio hook decides who is expected", "[mission][gate]") {
  GateSettings gs;
  gs.roster = {1, 2};
  gs.wait_s = 5.0;
  gs.expect = [](UavId id, std::int64_t step) { return !(id == 2 && step >= 10); };  // 2 out of range from step 10
  TelemetryGate g(gs);
  g.begin_step(3, 0.0, true);
  REQUIRE(g.ready(0.0));  // behind: nobody waited for (both lost now)
  g.fuse([](const IncomingSample&) { return estimation::SampleVerdict::kFused; });
  REQUIRE(g.missed() == std::vector<bool>{true, true});  // and both samples of step 3 missed
  g.offer(sample(1, 10, 20.0), 10, 20.0);
  g.begin_step(10, 1.0, false);
  REQUIRE(g.ready(1.0));  // 1 heard, 2 not expected
  g.fuse([](const IncomingSample&) { return estimation::SampleVerdict::kFused; });
  REQUIRE(g.missed() == std::vector<bool>{false, false});  // not expected is not missed
  const auto ev = g.take_events();
  REQUIRE(std::count_if(ev.begin(), ev.end(), [](const GateEvent& e) { return e.kind == GateEvent::Kind::kBack; }) == 1);
}

TEST_CASE("collector: every step once, in order, incomplete ones marked, a dead source costs one wait", "[mission][collector]") {
  CollectorSettings cs;
  cs.roster = {1, 2};
  cs.wait_s = 2.0;
  StepCollector c(cs);
  const auto state = [](std::int64_t k, std::uint32_t n) { return RelayStateIn{"relay", k, {}, n, {}, {}}; };
  const auto est = [](std::int64_t k, UavId id) { return EstimateIn{"relay", k, id, {}, true, 0.0}; };
  // Step 0 complete; data of step 1 arrives before step 0's (a burst after a stall).
  c.offer(state(1, 2));
  c.offer(est(1, 1));
  c.offer(est(1, 2));
  c.offer(TruthIn{1, 1, {}});
  c.offer(TruthIn{2, 1, {}});
  c.offer(state(0, 2));
  c.offer(est(0, 1));
  c.offer(est(0, 2));
  c.offer(TruthIn{1, 0, {}});
  REQUIRE_FALSE(c.poll(0.0));  // nothing due before a tick
  REQUIRE(c.awaiting() == 0);
  c.on_tick(1, 0.0);
  REQUIRE(c.awaiting() == 1);  // only truth2 of step 0
  REQUIRE_FALSE(c.poll(0.5));  // truth2 of step 0 missing: wait
  c.offer(TruthIn{2, 0, {}});
  auto s0 = c.poll(0.6);
  REQUIRE(s0);
  REQUIRE(s0->step == 0);
  REQUIRE(c.awaiting() == 0);  // step 1 is all here
  REQUIRE(s0->complete());
  auto s1 = c.poll(0.6);
  REQUIRE(s1);
  REQUIRE(s1->step == 1);
  REQUIRE(s1->complete());
  REQUIRE_FALSE(c.poll(0.6));
  // The relay dies at step 2: the step is written after one wait, marked.
  c.on_tick(4, 1.0);
  for (int k = 2; k <= 4; ++k) {
    c.offer(TruthIn{1, k, {}});
    c.offer(TruthIn{2, k, {}});
  }
  REQUIRE_FALSE(c.poll(2.9));
  auto s2 = c.poll(3.0);
  REQUIRE(s2);
  REQUIRE(s2->missing == std::vector<std::string>{"relay_state"});
  // ... and the next steps are not waited for: written at once, marked too.
  auto s3 = c.poll(3.0);
  auto s4 = c.poll(3.0);
  REQUIRE(s3);
  REQUIRE(s4);
  REQUIRE(s4->step == 4);
  REQUIRE(s4->missing == std::vector<std::string>{"relay_state"});
  auto ev = c.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].source == "relay");
  // Restarted relay publishes from step 6: waited for again from there.
  c.on_tick(6, 10.0);
  c.offer(state(6, 0));
  for (int k = 5; k <= 6; ++k) {
    c.offer(TruthIn{1, k, {}});
    c.offer(TruthIn{2, k, {}});
  }
  auto s5 = c.poll(10.0);
  REQUIRE(s5);
  REQUIRE_FALSE(s5->complete());  // written at once (relay not waited for before step 6)
  auto s6 = c.poll(10.0);
  REQUIRE(s6);
  REQUIRE(s6->complete());
  // Data for a step already written is counted, not silently merged.
  c.offer(TruthIn{1, 3, {}});
  REQUIRE(c.late() == 1);
  // A relay that was lost and now lags (its state of each step arrives after the step
  // was written) is waited for again from the next step: it does not stay lost.
  c.on_tick(7, 12.0);
  for (int k = 7; k <= 8; ++k) {
    c.offer(TruthIn{1, k, {}});
    c.offer(TruthIn{2, k, {}});
  }
  REQUIRE_FALSE(c.poll(12.0));  // step 7 waits for the relay (it delivered step 6)
  auto s7 = c.poll(14.0);       // ... until its wait ran out: lost again
  REQUIRE(s7);
  REQUIRE(s7->missing == std::vector<std::string>{"relay_state"});
  c.offer(state(7, 0));  // late for step 7: counted, and the relay is alive
  REQUIRE(c.late() == 2);
  c.on_tick(8, 14.0);
  REQUIRE_FALSE(c.poll(14.5));  // step 8 waits for it again
  c.offer(state(8, 0));
  auto s8 = c.poll(14.5);
  REQUIRE(s8);
  REQUIRE(s8->complete());
  // The end: whatever is due is handed out, marked.
  c.on_tick(10, 15.0);
  const auto rest = c.drain_due();
  REQUIRE(rest.size() == 2);
  REQUIRE(rest.back().step == 10);
  REQUIRE_FALSE(rest.back().complete());
}

TEST_CASE("collector: in lockstep a tracker's telemetry a relay missed makes the step incomplete naming both, in real time it does not",
          "[mission][collector]") {
  for (const bool lockstep : {true, false}) {
    for (const std::vector<std::string>& relays : {std::vector<std::string>{"relay"}, std::vector<std::string>{"relay1", "relay2"}}) {
      CollectorSettings cs;
      cs.roster = {1, 2, 3};
      cs.relays = relays;
      cs.telemetry_must_arrive = lockstep;
      StepCollector c(cs);
      c.on_tick(0, 0.0);
      for (UavId id : cs.roster) c.offer(TruthIn{id, 0, {}});
      for (const auto& r : relays) {
        // The last relay heard no sample of tracker 3 at step 0 (a deaf relay): it
        // still publishes its three estimates (3 predicted), and says what it missed.
        RelayStateIn st{r, 0, {}, 3, {}, {}};
        if (r == relays.back()) st.missed = {3};
        if (relays.size() > 1) st.missed_plans = {r == "relay1" ? 2u : 1u};  // each planned without the other's plan
        c.offer(st);
        for (UavId id : cs.roster) c.offer(EstimateIn{r, 0, id, {}, !(r == relays.back() && id == 3), 0.0});
      }
      const auto row = c.poll(0.0);  // everything is here: handed out at once, no wait
      REQUIRE(row);
      const std::string name = relays.size() == 1 ? "relay" : "relay2";
      INFO("lockstep " << lockstep << ", " << relays.size() << " relays");
      if (lockstep && relays.size() == 1) {
        REQUIRE(row->missing == std::vector<std::string>{"relay_telemetry3"});
      } else if (lockstep) {
        REQUIRE(row->missing == std::vector<std::string>{"relay2_telemetry3", "relay1_plan", "relay2_plan"});
      } else {
        REQUIRE(row->complete());
      }
    }
  }
}

TEST_CASE("collector: counts what the next row still waits for", "[mission][collector]") {
  CollectorSettings cs;
  cs.roster = {1, 2};
  cs.wait_s = 2.0;
  StepCollector c(cs);
  c.on_tick(0, 0.0);
  REQUIRE(c.awaiting() == 5);  // the relay's state, its 2 estimates, 2 truths
  c.offer(EstimateIn{"relay", 0, 2, {}, true, 0.0});
  c.offer(TruthIn{1, 0, {}});
  REQUIRE(c.awaiting() == 3);
  c.offer(RelayStateIn{"relay", 0, {}, 1, {}, {}});  // a state that counts 1 estimate: it is here
  REQUIRE(c.awaiting() == 1);                // truth2
  c.offer(TruthIn{2, 1, {}});                // a later step's data does not count
  REQUIRE(c.awaiting() == 1);
  c.offer(TruthIn{2, 0, {}});
  REQUIRE(c.awaiting() == 0);
  REQUIRE(c.poll(0.1));
  REQUIRE(c.awaiting() == 0);  // step 1 not due
}

TEST_CASE("airframe record: exact round trip, a restart flies every step exactly once", "[mission][airframe]") {
  const MissionRun run{0x9e3779b97f4a7c15ULL, "5", 7};
  const AirframeRecord r{run, 322, {mobility::Vec2(7264.862123456789, 1149.405), -0.2617993877991494, 40.0},
                         {mobility::Vec2(7342.136, 1128.699), -0.2617993877991494, 40.0}};
  const auto back = parse_airframe(format_airframe(r));
  REQUIRE(back);
  REQUIRE(back->step == 322);
  REQUIRE(back->at_step.position_m == r.at_step.position_m);
  REQUIRE(back->next.heading_rad == r.next.heading_rad);
  REQUIRE(back->run.id == run.id);
  REQUIRE(run_differences(back->run, run).empty());
  REQUIRE_FALSE(parse_airframe("322 7264.8 1149.4 -0.26 40\n"));  // the first format: not trusted
  REQUIRE_FALSE(parse_airframe("v2 322 1 2 3 4 5 6 7 8"));        // v2 named no run: not resumed
  REQUIRE_FALSE(parse_airframe("v3 9e3779b97f4a7c15 5 7 322 1 2 3"));  // torn
  REQUIRE_FALSE(parse_airframe("v3 9e37 5 7 322 1 2 3 4 5 6 7 8"));    // not a run id

  // A relay flying straight east at 40 m/s, 2 s steps: state at step k is x = 80 k.
  const auto at = [](std::int64_t k) { return mobility::RelayState{mobility::Vec2(80.0 * static_cast<double>(k), 0.0), 0.0, 40.0}; };
  // Killed at each point of step k: before its record is written (the newest record
  // is step k - 1's, the clock's newest tick is k), after the record but before the
  // step was reported done (record k, tick k: issue 8), after it was reported (tick k + 1),
  // and after a long outage (tick k + 30: held).
  const std::int64_t k = 322;
  struct Case {
    std::int64_t record_step, tick;
    ResumeKind kind;
  };
  for (const Case c : {Case{k - 1, k, ResumeKind::kNextStep}, Case{k, k, ResumeKind::kRepeatStep},
                       Case{k, k + 1, ResumeKind::kNextStep}, Case{k, k + 30, ResumeKind::kHeld},
                       Case{k, k - 5, ResumeKind::kBefore}}) {
    INFO("record " << c.record_step << ", tick " << c.tick);
    const AirframeRecord rec{run, c.record_step, at(c.record_step), at(c.record_step + 1)};
    const ResumePoint p = resume_from(rec, c.tick);
    REQUIRE(p.kind == c.kind);
    if (c.kind == ResumeKind::kNextStep || c.kind == ResumeKind::kRepeatStep) {
      REQUIRE(p.state.position_m == at(c.tick).position_m);  // flown from where the airframe is at that tick
    } else if (c.kind == ResumeKind::kHeld) {
      REQUIRE(p.state.position_m == at(c.record_step + 1).position_m);  // loitered: never skips ahead
    } else {
      REQUIRE(p.state.position_m == at(c.record_step).position_m);
    }
  }
}

TEST_CASE("airframe record: another mission run's record is told apart by run, scenario and seed, each named",
          "[mission][airframe]") {
  const MissionRun now{0x00000000000000a1ULL, "published 5", 1};
  // Whitespace in a scenario name is written as '_': the record is one line of tokens.
  AirframeRecord r{now, 10, {}, {}};
  const auto back = parse_airframe(format_airframe(r));
  REQUIRE(back);
  REQUIRE(back->run.scenario == "published_5");
  REQUIRE(run_differences(back->run, now).empty());
  REQUIRE(run_differences({0xa2, "published 5", 1}, now) == "run 00000000000000a2 vs 00000000000000a1");
  REQUIRE(run_differences({0xa1, "6", 1}, now) == "scenario 6 vs published_5");
  REQUIRE(run_differences({0xa2, "6", 3}, now) == "run 00000000000000a2 vs 00000000000000a1, scenario 6 vs published_5, seed 3 vs 1");
}

TEST_CASE("exit statuses: one table, the worst part decides a mission's status", "[mission][exit]") {
  REQUIRE(code(ExitStatus::kIncomplete) == 3);
  REQUIRE(code(ExitStatus::kAborted) == 4);
  REQUIRE(worst_exit(0, 3) == 3);
  REQUIRE(worst_exit(3, 1) == 1);
  REQUIRE(worst_exit(4, 1) == 4);
  REQUIRE(worst_exit(130, 4) == 130);
  REQUIRE(worst_exit(2, 130) == 2);
  REQUIRE(describe_exit(3) == "completed with incomplete steps");
}

// The radio's side of the gate against the in-process engine's rule (sim::run_online):
// samples of step k delivered with delay d are fused at step k + d, in roster order and
// step order, "heard" at that step; undelivered ones never. Decisions and samples reach
// the gate in random orders (a sample before or after its decision, early or just in
// time), as they may over DDS; the fused sequence must not depend on it.
TEST_CASE("gate with a radio: drops the undelivered, holds the delayed, fuses as the in-process run, in any arrival order",
          "[mission][gate][radio]") {
  constexpr int kSteps = 60;
  const std::vector<UavId> roster{1, 2, 3, 4};
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    // The decisions: delivered with probability 0.7, delay 0..3 steps.
    std::vector<std::vector<radio::Delivery>> decision(kSteps);
    std::map<std::int64_t, std::vector<std::pair<std::size_t, std::int64_t>>> due;  // the reference: arrival -> (tracker, step)
    long not_delivered = 0;
    for (std::int64_t k = 0; k < kSteps; ++k) {
      for (std::size_t i = 0; i < roster.size(); ++i) {
        radio::Delivery d;
        d.delivered = std::uniform_real_distribution<double>(0, 1)(rng) < 0.7;
        d.delay_steps = d.delivered ? static_cast<int>(rng() % 4) : 0;
        d.hops = d.delivered ? 1 : 0;
        decision[static_cast<std::size_t>(k)].push_back(d);
        if (d.delivered) {
          due[k + d.delay_steps].emplace_back(i, k);
        } else {
          ++not_delivered;
        }
      }
    }
    GateSettings gs;
    gs.roster = roster;
    gs.wait_s = 1e9;  // lockstep: nobody is lost, the gate must know when it has everything
    gs.radio = true;
    gs.future_step_tolerance = 1;
    TelemetryGate g(gs);
    struct Item {
      bool is_decision;
      std::size_t tracker;
      std::int64_t step;
    };
    std::vector<Item> pool;  // published, not yet arrived
    for (std::int64_t k = 0; k < kSteps; ++k) {
      pool.push_back({true, 0, k});
      for (std::size_t i = 0; i < roster.size(); ++i) pool.push_back({false, i, k});
      g.begin_step(k, 0.0, false);
      const double t = 2.0 * static_cast<double>(k);
      for (;;) {
        if (g.ready(0.0)) break;
        REQUIRE_FALSE(pool.empty());  // it waits for something that is on its way
        REQUIRE(g.awaiting() > 0);
        const std::size_t pick = rng() % pool.size();
        const Item it = pool[pick];
        pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(pick));
        if (it.is_decision) {
          REQUIRE(g.decide(it.step, decision[static_cast<std::size_t>(it.step)]));
        } else {
          const auto v = g.offer(sample(roster[it.tracker], it.step, 2.0 * static_cast<double>(it.step)), k, t);
          const bool delivered = decision[static_cast<std::size_t>(it.step)][it.tracker].delivered;
          // Dropped at once when its decision is known already, else when it comes.
          REQUIRE((v == GateVerdict::kQueued || (v == GateVerdict::kNotDelivered && !delivered)));
        }
      }
      std::vector<std::pair<std::size_t, std::int64_t>> fused;
      const auto heard = g.fuse([&](const IncomingSample& s) {
        fused.emplace_back(static_cast<std::size_t>(s.topic_id - 1), s.step);
        return estimation::SampleVerdict::kFused;
      });
      auto want = due[k];
      std::stable_sort(want.begin(), want.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      INFO("seed " << seed << " step " << k);
      REQUIRE(fused == want);
      std::vector<bool> want_heard(roster.size(), false);
      for (const auto& [i, step] : want) want_heard[i] = true;
      REQUIRE(heard == want_heard);
      REQUIRE(g.missed() == std::vector<bool>(roster.size(), false));  // whatever was due came
      REQUIRE_FALSE(g.decide(k, decision[static_cast<std::size_t>(k)]));  // a repeat changes nothing
    }
    for (const auto& it : pool) {  // the rest arrives after the mission
      if (it.is_decision) continue;
      (void)g.offer(sample(roster[it.tracker], it.step, 2.0 * static_cast<double>(it.step)), kSteps, 2.0 * kSteps);
    }
    REQUIRE(g.undelivered() == not_delivered);
    REQUIRE(g.take_events().empty());  // nobody lost: not delivered is not silent
  }
}

TEST_CASE("gate with a radio: waits for the decision, loses a tracker whose due sample never comes", "[mission][gate][radio]") {
  GateSettings gs;
  gs.roster = {1, 2};
  gs.wait_s = 1.0;
  gs.radio = true;
  TelemetryGate g(gs);
  g.begin_step(0, 0.0, false);
  REQUIRE(g.offer(sample(1, 0, 0.0), 0, 0.0) == GateVerdict::kQueued);
  REQUIRE(g.offer(sample(2, 0, 0.0), 0, 0.0) == GateVerdict::kQueued);
  REQUIRE_FALSE(g.decided(0));
  REQUIRE(g.awaiting() == 1);       // the decision
  REQUIRE_FALSE(g.ready(100.0));    // however long: without it nobody knows who is due
  // Tracker 2's sample is not delivered; tracker 1's arrives two steps later.
  REQUIRE(g.decide(0, {radio::Delivery{true, 2, 2}, radio::Delivery{false, 0, 0}}));
  REQUIRE(g.undelivered() == 1);
  REQUIRE(g.ready(0.0));            // nothing is due at step 0
  REQUIRE(g.fuse([](const IncomingSample&) { return estimation::SampleVerdict::kFused; }) == std::vector<bool>{false, false});
  REQUIRE(g.missed() == std::vector<bool>{false, false});  // delayed and not delivered: neither is missed
  REQUIRE(g.queued() == 1);         // held
  // Step 1: both delivered at once; tracker 2's never comes: lost after the wait.
  g.begin_step(1, 10.0, false);
  REQUIRE(g.decide(1, {radio::Delivery{true, 1, 0}, radio::Delivery{true, 1, 0}}));
  REQUIRE(g.offer(sample(1, 1, 2.0), 1, 2.0) == GateVerdict::kQueued);
  REQUIRE(g.awaiting() == 1);
  REQUIRE_FALSE(g.ready(10.5));
  REQUIRE(g.ready(11.0));
  const auto ev = g.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == GateEvent::Kind::kLostSilent);
  REQUIRE(ev[0].id == 2);
  REQUIRE(g.fuse([](const IncomingSample&) { return estimation::SampleVerdict::kFused; }) == std::vector<bool>{true, false});
  REQUIRE(g.missed() == std::vector<bool>{false, true});  // delivered by the radio, never arrived
  // Step 2: the held sample of step 0 arrives and is heard; a sample the radio did not
  // deliver, arriving after its decision, is dropped at once.
  g.begin_step(2, 20.0, false);
  REQUIRE(g.decide(2, {radio::Delivery{false, 0, 0}, radio::Delivery{false, 0, 0}}));
  REQUIRE(g.offer(sample(1, 2, 4.0), 2, 4.0) == GateVerdict::kNotDelivered);
  REQUIRE(g.ready(20.0));
  std::vector<std::int64_t> steps;
  REQUIRE(g.fuse([&](const IncomingSample& s) {
    steps.push_back(s.step);
    return estimation::SampleVerdict::kFused;
  }) == std::vector<bool>{true, false});
  REQUIRE(steps == std::vector<std::int64_t>{0});
  REQUIRE(g.undelivered() == 2);
}

namespace {
PlanIn plan_of(std::size_t relay, std::int64_t step, double x) { return {relay, step, {mobility::Vec2(x, 0.0)}}; }
}  // namespace

TEST_CASE("plan exchange: relay k waits for the plans before it of this step and after it of the step before",
          "[mission][plans]") {
  PlanExchange x({3, 1, 2.0});  // relay 2 of 3
  x.begin_step(0, 0.0);
  REQUIRE(x.awaiting() == 1);  // step 0: relay 1's plan of step 0 only (relay 3 has made none)
  REQUIRE_FALSE(x.ready(0.5));
  REQUIRE_FALSE(x.offer(plan_of(1, 0, 9.0)));  // its own: ignored
  REQUIRE_FALSE(x.offer(plan_of(3, 0, 9.0)));  // no such relay
  REQUIRE_FALSE(x.offer(plan_of(0, 0, std::nan(""))));  // not a place: refused, never a node
  REQUIRE_FALSE(x.offer({0, 0, {}}));                   // no positions
  REQUIRE(x.offer(plan_of(2, 0, 30.0)));       // relay 3's plan of step 0: not needed before step 1
  REQUIRE(x.awaiting() == 1);
  REQUIRE(x.offer(plan_of(0, 0, 10.0)));
  REQUIRE(x.ready(0.6));
  auto b = x.board();
  REQUIRE(b[0].step == 0);
  REQUIRE(b[0].positions_m.front().x() == 10.0);
  REQUIRE(b[2].step == -1);  // relay 3's plan of step 0 is not known at step 0 in the engine's order
  REQUIRE(b[2].alive);

  REQUIRE_FALSE(x.offer(plan_of(0, 1000, 9.0)));  // far beyond this step: refused
  x.begin_step(1, 1.0);
  REQUIRE(x.awaiting() == 1);  // relay 3's of step 0 is in; relay 1's of step 1 is not
  REQUIRE(x.offer(plan_of(2, 1, 31.0)));  // relay 3 ahead (a later step): not used at step 1
  REQUIRE(x.offer(plan_of(0, 1, 11.0)));
  REQUIRE(x.ready(1.1));
  b = x.board();
  REQUIRE(b[0].step == 1);
  REQUIRE(b[2].step == 0);
  REQUIRE(b[2].positions_m.front().x() == 30.0);
  REQUIRE(x.take_events().empty());
}

TEST_CASE("plan exchange: a silent peer is lost after one wait, not waited for, and back with its next plan",
          "[mission][plans][faults]") {
  PlanExchange x({2, 1, 2.0});  // relay 2 of 2
  x.begin_step(0, 0.0);
  REQUIRE(x.offer(plan_of(0, 0, 1.0)));
  REQUIRE(x.ready(0.0));
  REQUIRE(x.missed().empty());
  x.begin_step(1, 10.0);
  REQUIRE_FALSE(x.ready(11.9));
  REQUIRE(x.ready(12.0));  // the wait is over: relay 1 is lost
  REQUIRE(x.missed() == std::vector<std::size_t>{0});  // alive, silent: planned without it
  auto ev = x.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == PeerEvent::Kind::kLostSilent);
  REQUIRE(ev[0].relay == 0);
  REQUIRE(ev[0].step == 1);
  REQUIRE_FALSE(x.board()[0].alive);  // not a node: planned around, never with
  x.begin_step(2, 20.0);
  REQUIRE(x.awaiting() == 0);  // lost: not waited for
  REQUIRE(x.ready(20.0));
  REQUIRE(x.missed() == std::vector<std::size_t>{0});  // not waited for, still missed
  REQUIRE(x.offer(plan_of(0, 2, 3.0)));  // it plans again
  REQUIRE(x.missed().empty());
  ev = x.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == PeerEvent::Kind::kBack);
  x.begin_step(3, 30.0);
  REQUIRE(x.awaiting() == 1);  // waited for again
  REQUIRE(x.board()[0].alive);
  REQUIRE(x.board()[0].step == 2);  // its newest until step 3's comes
  REQUIRE(x.missed() == std::vector<std::size_t>{0});
  x.set_alive(0, false);  // its writer left: lost at once, no wait
  REQUIRE(x.awaiting() == 0);
  REQUIRE(x.missed().empty());  // dead, as the engine's dead relay: not a miss
  ev = x.take_events();
  REQUIRE(ev.size() == 1);
  REQUIRE(ev[0].kind == PeerEvent::Kind::kLostLiveliness);
  REQUIRE_THROWS_AS(PlanExchange({2, 2, 1.0}), std::invalid_argument);
}

TEST_CASE("miss tally: steps with a miss and misses per source agree with a count by hand, and say so in words",
          "[mission][misses]") {
  MissTally t;
  REQUIRE(t.describe("tracker").empty());
  REQUIRE(t.add({}) == 0);
  // 40 steps: tracker 3 missed at every third, tracker 1 at every fifth.
  std::map<std::uint32_t, long> by_hand;
  long steps_by_hand = 0;
  for (int k = 0; k < 40; ++k) {
    std::vector<std::uint32_t> ids;
    if (k % 5 == 0) ids.push_back(1);
    if (k % 3 == 0) ids.push_back(3);
    for (auto id : ids) ++by_hand[id];
    steps_by_hand += ids.empty() ? 0 : 1;
    REQUIRE(t.add(ids) == (ids.empty() ? 0 : steps_by_hand));
  }
  REQUIRE(t.steps() == steps_by_hand);
  REQUIRE(t.by_id() == by_hand);
  REQUIRE(t.describe("tracker") == "tracker 1 at 8 steps, tracker 3 at 14 steps");
  MissTally once;
  once.add({2});
  REQUIRE(once.describe("relay") == "relay 2 at 1 step");
  // The logs thin out: the first ten, then every thousandth.
  long logged = 0;
  for (long n = 1; n <= 3000; ++n) logged += log_nth(n) ? 1 : 0;
  REQUIRE(logged == 13);
  REQUIRE_FALSE(log_nth(0));
}

TEST_CASE("protocol: the version announced in user data is read back, and a participant of this namespace speaking "
          "another one is found, other namespaces ignored",
          "[mission][protocol]") {
  const std::string ours = "run=launch:1;" + protocol_announcement("0.1.0") + ";mission=m.yaml";
  REQUIRE(announced_protocol(ours) == kProtocolVersion);
  REQUIRE(announced_build(ours) == "0.1.0");
  REQUIRE_FALSE(announced_protocol("run=launch:1;mission=m.yaml"));  // before version 2: nothing announced
  REQUIRE_FALSE(announced_protocol("protocol=two"));
  REQUIRE_FALSE(announced_protocol("protocol=0"));
  REQUIRE_FALSE(announced_protocol("myprotocol=2"));  // a key is a whole key
  REQUIRE(announced_protocol("protocol=7") == 7);
  REQUIRE(announced_build("run=x") == "");

  const std::vector<DiscoveredParticipant> same{{"uavrelay/tracker1", ours}, {"uavrelay/relay", ours}};
  REQUIRE_FALSE(find_protocol_mismatch("uavrelay/", kProtocolVersion, same));
  // Another namespace, or not a uavrelay participant: another mission, not compared.
  auto others = same;
  others.push_back({"uavrelay/alpha/tracker1", "protocol=1"});
  others.push_back({"rosbag2", ""});
  REQUIRE_FALSE(find_protocol_mismatch("uavrelay/", kProtocolVersion, others));
  // An older build in this namespace (nothing announced), then a newer one.
  auto old = others;
  old.push_back({"uavrelay/tracker3", "run=launch:1;mission=m.yaml"});
  const auto a = find_protocol_mismatch("uavrelay/", kProtocolVersion, old);
  REQUIRE(a);
  REQUIRE(a->peer == "uavrelay/tracker3");
  REQUIRE(a->protocol == "1 (none announced)");
  REQUIRE(a->build.empty());
  const auto b = find_protocol_mismatch("uavrelay/alpha/", kProtocolVersion, {{"uavrelay/alpha/relay", "protocol=9;version=0.3.0"}});
  REQUIRE(b);
  REQUIRE(b->protocol == "9");
  REQUIRE(b->build == "0.3.0");
}

TEST_CASE("protocol: the likely cause of a process not heard, from what discovery shows", "[mission][protocol]") {
  const int v = kProtocolVersion;
  const std::string ours = protocol_announcement("0.1.0");
  // Nothing of uavrelay at all: the network or the domain.
  REQUIRE_THAT(unmatched_cause("tracker2", "uavrelay/", v, {{"rosbag2", ""}}), Catch::Matchers::Contains("nothing of uavrelay discovered"));
  // Others of the mission, not it.
  REQUIRE(unmatched_cause("tracker2", "uavrelay/", v, {{"uavrelay/relay", ours}}) == "not discovered: not running, or on another DDS domain");
  // Under another namespace, or with none while this mission has one.
  REQUIRE(unmatched_cause("tracker2", "uavrelay/", v, {{"uavrelay/relay", ours}, {"uavrelay/bravo/tracker2", ours}}) ==
          "not in this mission's namespace: a tracker2 runs with namespace 'bravo'");
  REQUIRE(unmatched_cause("tracker2", "uavrelay/alpha/", v, {{"uavrelay/tracker2", ours}}) ==
          "not in this mission's namespace: a tracker2 runs with no namespace");
  // Discovered: another protocol, or its health did not come.
  REQUIRE_THAT(unmatched_cause("tracker2", "uavrelay/", v, {{"uavrelay/tracker2", "run=x"}}),
               Catch::Matchers::Contains("discovered, but it speaks protocol 1 (none announced)"));
  REQUIRE_THAT(unmatched_cause("tracker2", "uavrelay/", v, {{"uavrelay/tracker2", ours}}),
               Catch::Matchers::Contains("discovered, but its health samples did not arrive"));
  // A longer name that ends alike is not it ("tracker12" is not "tracker2").
  REQUIRE(unmatched_cause("tracker2", "uavrelay/", v, {{"uavrelay/tracker12", ours}}) == "not discovered: not running, or on another DDS domain");
}

TEST_CASE("follower status: 0 finished, 3 finished with skipped steps where they count, 4 the clock lost, the signal's status", "[mission][ticks]") {
  CHECK(follow_status(FollowEnd::kFinished, 0, true, 0) == 0);
  CHECK(follow_status(FollowEnd::kFinished, 2, true, 0) == 3);
  CHECK(follow_status(FollowEnd::kFinished, 2, false, 0) == 0);  // the recorder counts rows, not steps
  CHECK(follow_status(FollowEnd::kClockLost, 0, true, 0) == 4);
  CHECK(follow_status(FollowEnd::kClockLost, 5, true, 0) == 4);
  CHECK(follow_status(FollowEnd::kSignalled, 0, true, 130) == 130);
  CHECK(follow_status(FollowEnd::kSignalled, 3, true, 4) == 4);  // ABORT
}
