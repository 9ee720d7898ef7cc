// The relay's loop (mission::RelayStepper) over in-memory ports and simulated time:
// the in-process engine's steps bit for bit, a silent tracker, a silent radio, a
// mismatched radio decision, resuming from the airframe's record, bad samples, a stop,
// several relays' plan exchange and an autopilot's fix.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "uavrelay/mission/relay_stepper.hpp"
#include "mission_fixture.hpp"

using namespace uavrelay;
using namespace uavrelay::mission;

namespace {

class FakeRelayPorts final : public RelayPorts {
 public:
  double t_s = 100.0;  // simulated wall time
  TickView view;
  std::vector<IncomingSample> telemetry;
  std::vector<RadioDecisionIn> decisions;
  std::vector<PlanIn> plans;
  std::set<std::uint32_t> dead;
  bool stop = false;
  std::optional<mobility::RelayState> fix;
  std::vector<mobility::RelayState> flown;
  std::vector<RelayStepOut> published;
  std::vector<AirframeRecord> saved;
  std::vector<std::pair<Level, std::string>> lines;

  double now_s() override { return t_s; }
  bool stop_requested() override { return stop; }
  TickView ticks() override { return view; }
  void take_telemetry(std::vector<IncomingSample>& out) override {
    out.insert(out.end(), telemetry.begin(), telemetry.end());
    telemetry.clear();
  }
  void take_decisions(std::vector<RadioDecisionIn>& out) override {
    out.insert(out.end(), decisions.begin(), decisions.end());
    decisions.clear();
  }
  void take_peer_plans(std::vector<PlanIn>& out) override {
    out.insert(out.end(), plans.begin(), plans.end());
    plans.clear();
  }
  bool tracker_alive(std::uint32_t id) override { return dead.count(id) == 0; }
  bool peer_alive(std::size_t) override { return true; }
  void wait(double max_s, std::size_t) override { t_s += max_s; }
  std::optional<mobility::RelayState> own_state(double) override { return fix; }
  void fly_to(const mobility::RelayState& next) override { flown.push_back(next); }
  void publish(const RelayStepOut& out) override { published.push_back(out); }
  void save_airframe(const AirframeRecord& r) override { saved.push_back(r); }
  void say(Level level, const std::string& line) override { lines.emplace_back(level, line); }

  [[nodiscard]] bool said(const std::string& part) const {
    return std::any_of(lines.begin(), lines.end(), [&](const auto& l) { return l.second.find(part) != std::string::npos; });
  }
};

RelayStepperSettings stepper_settings(const mobility::Trajectory& truth, const sim::RunSettings& rs) {
  RelayStepperSettings s;
  s.relay = rs.relay;
  s.relay.step_s = truth.step_s;
  s.roster = truth.ids;
  s.timings = ProtocolTimings::from_lease(2.0, true, truth.step_s);
  s.lockstep = true;
  s.window = 1;
  s.step_s = truth.step_s;
  return s;
}

// Every tracker's sensor, drawing exactly what the in-process engine draws.
struct Sensors {
  std::vector<sim::TrackerNode> nodes;
  Sensors(const mobility::Trajectory& truth, const sim::RunSettings& rs) {
    for (auto id : truth.ids) nodes.emplace_back(id, rs.sensors, rs.seed);
  }
  std::vector<IncomingSample> at(const mobility::Trajectory& truth, std::int64_t k, std::set<std::uint32_t> silent = {}) {
    std::vector<IncomingSample> out;
    const double t = static_cast<double>(k) * truth.step_s;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      auto s = nodes[i].sense(truth.states[static_cast<std::size_t>(k)][i], t);
      if (silent.count(truth.ids[i]) == 0) out.push_back({truth.ids[i], k, s});
    }
    return out;
  }
};

Tick tick_of(std::int64_t k, double step_s, std::uint64_t run_id = 7) {
  return {k, static_cast<double>(k) * step_s, false, run_id, 0};
}

// Announces tick k (the follower took it) and offers its samples, then flies it.
RelayStepper::StepEnd fly(RelayStepper& stepper, FakeRelayPorts& ports, std::int64_t k, double step_s,
                          std::vector<IncomingSample> samples) {
  ports.view = {k, k - 1, static_cast<double>(k) * step_s, 1};  // the tick arrived: pending
  ports.telemetry = std::move(samples);
  (void)stepper.idle();
  ports.view = {k, k, static_cast<double>(k) * step_s, 0};  // taken: the step begins
  return stepper.step(tick_of(k, step_s));
}

// One relay under test: the mission, its settings (tweaked before the stepper is made),
// the fake ports and the trackers' sensors.
struct Rig {
  mobility::Trajectory truth;
  sim::RunSettings rs = test::hybrid_settings();
  RelayStepperSettings settings;
  FakeRelayPorts ports;
  Sensors sensors;
  std::unique_ptr<RelayStepper> stepper;
  explicit Rig(int steps, const std::function<void(RelayStepperSettings&)>& tweak = {}, std::optional<AirframeRecord> record = {})
      : truth(test::short_scenario(steps)), settings(stepper_settings(truth, rs)), sensors(truth, rs) {
    if (tweak) tweak(settings);
    stepper = std::make_unique<RelayStepper>(ports, settings, std::move(record), MissionRun{0, "1", rs.seed});
  }
  /// Flies step k with every tracker's sample but those of `silent`.
  RelayStepper::StepEnd step(std::int64_t k, const std::set<std::uint32_t>& silent = {}) {
    return fly(*stepper, ports, k, truth.step_s, sensors.at(truth, k, silent));
  }
};

}  // namespace

TEST_CASE("relay stepper: flies the in-process engine's steps bit for bit", "[mission][relay_stepper]") {
  Rig r(40);
  const auto expected = sim::run_online(r.truth, r.rs);
  for (std::int64_t k = 0; k < 40; ++k) REQUIRE(r.step(k) == RelayStepper::StepEnd::kDone);
  REQUIRE(r.ports.published.size() == expected.rows.size());
  for (std::size_t k = 0; k < expected.rows.size(); ++k) {
    const auto& out = r.ports.published[k];
    const auto& row = expected.rows[k];
    INFO("step " << k);
    CHECK(out.relay.state.position_m == row.relay.position_m);
    CHECK(out.relay.state.heading_rad == row.relay.heading_rad);
    CHECK(out.relay.state.speed_mps == row.relay.speed_mps);
    REQUIRE(out.estimates.size() == r.truth.ids.size());
    for (std::size_t i = 0; i < r.truth.ids.size(); ++i) {
      CHECK(out.estimates[i].estimate.position_m().head<2>() == row.estimate_m[i]);
      CHECK(out.estimates[i].heard);
      CHECK(out.estimates[i].heard == row.heard[i]);
    }
    CHECK(out.missed_uav_ids.empty());
    // The record names this run and holds where the airframe goes next.
    CHECK(r.ports.saved[k].run.id == 7);
    CHECK(r.ports.saved[k].step == static_cast<std::int64_t>(k));
    CHECK(r.ports.saved[k].next.position_m == out.relay.next.position_m);
  }
  CHECK(r.stepper->fold_misses(0) == 0);
  CHECK(r.ports.t_s == 100.0);  // nobody was waited for: every sample was there
  std::ostringstream csv;
  r.stepper->write_verdicts(csv);
  CHECK(csv.str().rfind("uav_id,verdict,count\n1,initialized,1\n1,fused,39\n", 0) == 0);
}

TEST_CASE("relay stepper: a silent tracker is waited for once, then every lockstep step lacks it", "[mission][relay_stepper]") {
  Rig r(5);
  const std::uint32_t silent = r.truth.ids[1];
  std::vector<double> waited_s;
  for (std::int64_t k = 0; k < 5; ++k) {
    const double before = r.ports.t_s;
    REQUIRE(r.step(k, {silent}) == RelayStepper::StepEnd::kDone);
    waited_s.push_back(r.ports.t_s - before);
    CHECK(r.ports.published.back().missed_uav_ids == std::vector<std::uint32_t>{silent});
  }
  // Waited the relay's tracker wait (in 20 ms sleeps) at step 0; lost from then on.
  const double wait_s = r.settings.timings.relay_waits_for_tracker_s;
  CHECK(waited_s[0] >= wait_s);
  CHECK(waited_s[0] < wait_s + 0.05);
  for (std::size_t k = 1; k < waited_s.size(); ++k) CHECK(waited_s[k] == 0.0);
  CHECK(r.ports.published.back().estimates.size() == r.truth.ids.size() - 1);  // never heard: no estimate
  CHECK(r.ports.said(fmt::format("tracker {} silent for 2.000 s at step 0", silent)));
  CHECK(r.ports.said(fmt::format("step 0: telemetry of tracker {} not here when the step was fused: the step is incomplete (#1)", silent)));
  CHECK(r.stepper->telemetry_missed().steps() == 5);
  CHECK(r.stepper->fold_misses(0) == 3);
  CHECK(r.ports.said(fmt::format("telemetry missed at 5 steps: tracker {} at 5 steps (lockstep: those steps are incomplete)", silent)));
  // A signal's status is not made "incomplete".
  CHECK(r.stepper->fold_misses(130) == 130);
}

TEST_CASE("relay stepper: a tracker whose writer is gone is not waited for, and real time makes misses events", "[mission][relay_stepper]") {
  Rig r(3, [](RelayStepperSettings& s) { s.lockstep = false; });
  const std::uint32_t gone = r.truth.ids[2];
  REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
  r.ports.dead.insert(gone);  // heard at step 0, then its writer left
  for (std::int64_t k = 1; k < 3; ++k) {
    REQUIRE(r.step(k, {gone}) == RelayStepper::StepEnd::kDone);
    CHECK(r.ports.published.back().estimates[2].stale);  // predicted from its filter
  }
  CHECK(r.ports.t_s == 100.0);
  CHECK(r.ports.said(fmt::format("tracker {} left (liveliness lost) at step 1", gone)));
  CHECK(r.ports.said(fmt::format("step 1: telemetry of tracker {} not here when the step was fused (#1)", gone)));
  CHECK(r.stepper->fold_misses(0) == 0);
  CHECK(r.ports.said("(real time: events, fused late or predicted)"));
}

TEST_CASE("relay stepper: with a newer tick already waiting the relay catches up instead of waiting", "[mission][relay_stepper]") {
  Rig r(3);  // window 1
  const std::uint32_t late = r.truth.ids[0];
  REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
  // Step 1 begins with tick 2 already behind it: the late tracker is not waited for.
  r.ports.view = {2, 1, 2.0 * r.truth.step_s, 1};
  r.ports.telemetry = r.sensors.at(r.truth, 1, {late});
  REQUIRE(r.stepper->step(tick_of(1, r.truth.step_s)) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.t_s == 100.0);
  CHECK(r.ports.published.back().missed_uav_ids == std::vector<std::uint32_t>{late});
  CHECK(r.ports.said(fmt::format("step 1: telemetry of tracker {} not here when the step was fused: the step is incomplete (#1)", late)));
  // Step 2: its sample is there again, nothing missed.
  REQUIRE(r.step(2) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.published.back().missed_uav_ids.empty());
  CHECK(r.ports.published.back().estimates[0].heard);
}

TEST_CASE("relay stepper: no decision from the radio ends the mission after the relay's radio wait", "[mission][relay_stepper]") {
  Rig r(3, [](RelayStepperSettings& s) {
    s.radio = true;
    s.radio_topic = "rt/sim/radio";
  });
  CHECK(r.step(0) == RelayStepper::StepEnd::kRadioSilent);
  const double wait_s = r.settings.timings.relay_waits_for_radio_s;
  CHECK(r.ports.t_s - 100.0 > wait_s);
  CHECK(r.ports.t_s - 100.0 < wait_s + 0.05);
  CHECK(r.ports.published.empty());
  CHECK(r.ports.said("step 0: no decision from the simulated radio (uavrelay-radio, rt/sim/radio) within 14 s: aborting"));
}

TEST_CASE("relay stepper: the radio's decision is fused as decided, and one for other trackers is refused", "[mission][relay_stepper]") {
  Rig r(3, [](RelayStepperSettings& s) { s.radio = true; });
  const auto n = r.truth.ids.size();
  // Step 0: every sample delivered but tracker 1's.
  RadioDecisionIn d{0, r.truth.ids, std::vector<bool>(n, true), std::vector<std::int32_t>(n, 1), std::vector<std::int32_t>(n, 0)};
  d.delivered[0] = false;
  d.hops[0] = 0;
  r.ports.decisions = {d};
  REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
  const auto& out = r.ports.published.back();
  CHECK(out.estimates.size() == n - 1);  // tracker 1 never heard
  CHECK(out.missed_uav_ids.empty());     // a sample the radio dropped is not missed
  CHECK(r.stepper->summary(0).find("not delivered by the radio 1") != std::string::npos);
  RadioDecisionIn other = d;
  other.step = 1;
  other.uav_ids.back() += 100;
  r.ports.decisions = {other};
  CHECK_THROWS_WITH(r.step(1), Catch::Contains("radio decision of step 1 is not for this mission's trackers"));
}

TEST_CASE("relay stepper: a restart resumes from the airframe's record of its run, not from another run's", "[mission][relay_stepper]") {
  const mobility::RelayState at{{1000.0, -500.0}, 0.25, 20.0};
  const mobility::RelayState next{{1040.0, -490.0}, 0.3, 21.0};
  const std::uint64_t seed = test::hybrid_settings().seed;
  SECTION("the same run: step 5 flies from the record of step 4's command") {
    Rig r(8, {}, AirframeRecord{{7, "1", seed}, 4, at, next});
    for (int k = 0; k < 5; ++k) (void)r.sensors.at(r.truth, k);  // (the trackers flew on meanwhile)
    REQUIRE(r.step(5) == RelayStepper::StepEnd::kDone);
    CHECK(r.ports.published.back().relay.state.position_m == next.position_m);
    CHECK(r.ports.published.back().relay.state.heading_rad == next.heading_rad);
    CHECK(r.ports.said("resuming at step 5 from the airframe's record of step 4 (the step after the record)"));
  }
  SECTION("another run: flown from the start, and said") {
    Rig r(8, {}, AirframeRecord{{8, "1", seed}, 4, at, next});
    Rig fresh(8);
    REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
    REQUIRE(fresh.step(0) == RelayStepper::StepEnd::kDone);
    CHECK(r.ports.published.back().relay.state.position_m == fresh.ports.published.back().relay.state.position_m);
    CHECK(r.ports.published.back().relay.state.position_m != next.position_m);
    CHECK(r.ports.said("holds the airframe record of another mission run (step 4;"));
  }
}

TEST_CASE("relay stepper: bad samples are refused, counted per tracker and named by field", "[mission][relay_stepper]") {
  Rig r(3, [](RelayStepperSettings& s) { s.telemetry_topic = [](std::uint32_t id) { return fmt::format("rt/tracker{}/telemetry", id); }; });
  const auto a = r.truth.ids[0], b = r.truth.ids[1];
  REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
  auto samples = r.sensors.at(r.truth, 1);
  IncomingSample nan = samples[0];
  nan.sample.velocity_mps.x() = std::numeric_limits<double>::quiet_NaN();
  IncomingSample wrong_id = samples[1];  // b's topic, a's id
  wrong_id.sample.id = a;
  samples.push_back(nan);
  samples.push_back(wrong_id);
  REQUIRE(fly(*r.stepper, r.ports, 1, r.truth.step_s, samples) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.said(fmt::format("rejected sample #1 on rt/tracker{}/telemetry (uav_id {}, step 1): velocity_mps[0] = nan is not finite", a, a)));
  CHECK(r.ports.said(fmt::format("rejected sample #1 on rt/tracker{}/telemetry (uav_id {}, step 1)", b, a)));
  CHECK(r.ports.published.back().rejected_total == 2);
  std::ostringstream csv;
  r.stepper->write_verdicts(csv);
  CHECK(csv.str().find(fmt::format("{},rejected_non_finite,1\n", a)) != std::string::npos);
  CHECK(csv.str().find("0,rejected_unknown_id,1\n") != std::string::npos);  // (another UAV's id: under id 0)
  CHECK(r.ports.published.back().missed_uav_ids.empty());  // every genuine sample was there
}

TEST_CASE("relay stepper: a stop request ends the step before anything is published", "[mission][relay_stepper]") {
  Rig r(3);
  r.ports.stop = true;
  CHECK(r.step(0, {r.truth.ids[0]}) == RelayStepper::StepEnd::kSignalled);
  CHECK(r.ports.published.empty());
  CHECK(r.ports.saved.empty());
}

TEST_CASE("relay stepper: several relays plan with the peer's plan of the step before, and say when it is late", "[mission][relay_stepper]") {
  Rig r(4, [](RelayStepperSettings& s) {
    s.relays = 2;
    s.self = 0;
  });
  REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.published.back().missed_plans.empty());  // step 0 needs no plan
  const double before = r.ports.t_s;
  REQUIRE(r.step(1) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.published.back().missed_plans == std::vector<std::uint32_t>{2});
  CHECK(r.ports.t_s - before >= r.settings.timings.relay_waits_for_tracker_s);
  CHECK(r.ports.said("relay2 silent for 2.000 s at step 1: planning without it, its airframe loiters"));
  // Relay 2's plan of step 1 arrives: step 2 plans with it, nothing missed, and relay 2 is back.
  r.ports.plans = {PlanIn{1, 1, {{500.0, 500.0}, {520.0, 510.0}}}};
  const double before2 = r.ports.t_s;
  REQUIRE(r.step(2) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.published.back().missed_plans.empty());
  CHECK(r.ports.t_s == before2);
  CHECK(r.ports.said("relay2 is back (its plan of step 1): planning with it again"));
  r.ports.plans = {PlanIn{1, 2, {{std::numeric_limits<double>::quiet_NaN(), 0.0}}}};
  REQUIRE(r.step(3) == RelayStepper::StepEnd::kDone);
  CHECK(r.stepper->plans_refused() == 1);
  CHECK(r.ports.said("refused plan #1 on relay2/plan (step 2)"));
  CHECK(r.stepper->fold_misses(0) == 3);
  CHECK(r.ports.said("planned without another relay's plan at 2 steps: relay 2 at 2 steps (lockstep: those steps are incomplete)"));
}

TEST_CASE("relay stepper: an autopilot's fix is where the step is planned from, and the plan's move goes to it", "[mission][relay_stepper]") {
  Rig r(3, [](RelayStepperSettings& s) {
    s.autopilot = true;
    s.autopilot_max_age_s = 0.5;
  });
  r.ports.fix = mobility::RelayState{{200.0, 300.0}, 1.0, 15.0};
  REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.published.back().relay.state.position_m == r.ports.fix->position_m);
  REQUIRE(r.ports.flown.size() == 1);
  CHECK(r.ports.flown[0].position_m == r.ports.published.back().relay.next.position_m);
  r.ports.fix.reset();
  REQUIRE(r.step(1) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.published.back().relay.state.position_m == r.ports.flown[0].position_m);  // its own prediction
  CHECK(r.ports.said("step 1: no fix from the autopilot for 0.5 s: planning from the relay's own prediction (#1)"));
  r.stepper->say_totals();
  CHECK(r.ports.said("1 steps planned without a fresh fix from the autopilot"));
}

// The simulated radio in real time (issue #35, item 4): a sample the radio cut is never
// heard; one delivered but not here when its step is fused is missed there (the trace's
// tracker<i>_late), fused late at the next step, and heard at neither; a delayed one is
// heard at its arrival step. Misses are events: the mission stays complete.
TEST_CASE("relay stepper: in real time under the radio a delivered sample that came after its step is fused late, a cut one never",
          "[mission][relay_stepper][radio]") {
  Rig r(5, [](RelayStepperSettings& s) {
    s.radio = true;
    s.lockstep = false;
  });
  const auto n = r.truth.ids.size();
  const auto a = r.truth.ids[0], b = r.truth.ids[1];
  const auto decision = [&](std::int64_t k) {
    return RadioDecisionIn{k, r.truth.ids, std::vector<bool>(n, true), std::vector<std::int32_t>(n, 1), std::vector<std::int32_t>(n, 0)};
  };
  const auto fused = [&](std::uint32_t id) {
    for (const auto& e : r.ports.published.back().estimates) {
      if (e.uav_id == id) return e;
    }
    FAIL("no estimate of tracker " << id);
    return EstimateOut{};
  };
  r.ports.decisions = {decision(0)};
  REQUIRE(r.step(0) == RelayStepper::StepEnd::kDone);
  CHECK(fused(a).heard);
  // Step 1: delivered, but a's sample is still on the network when the wait ends.
  r.ports.decisions = {decision(1)};
  const auto a_late = r.sensors.at(r.truth, 1).front();
  REQUIRE(r.step(1, {a}) == RelayStepper::StepEnd::kDone);
  CHECK(r.ports.published.back().missed_uav_ids == std::vector<std::uint32_t>{a});
  CHECK_FALSE(fused(a).heard);
  CHECK(fused(a).samples_fused == 1);
  // Step 2: a's step-1 sample comes now; the radio cut a's step-2 sample and delays b's.
  auto d2 = decision(2);
  d2.delivered[0] = false;
  d2.hops[0] = 0;
  d2.delay_steps[1] = 1;
  r.ports.decisions = {d2};
  auto samples = r.sensors.at(r.truth, 2);
  samples.push_back(a_late);
  REQUIRE(fly(*r.stepper, r.ports, 2, r.truth.step_s, samples) == RelayStepper::StepEnd::kDone);
  CHECK_FALSE(fused(a).heard);            // cut at step 2: the late one does not count as heard
  CHECK(fused(a).samples_fused == 2);     // ... but it was fused (late)
  CHECK_FALSE(fused(b).heard);            // on its way one step more
  CHECK(r.ports.published.back().missed_uav_ids.empty());  // a cut or delayed sample is not missed
  // Step 3: b's step-2 sample arrives and is heard; a's step-3 sample too.
  r.ports.decisions = {decision(3)};
  REQUIRE(r.step(3) == RelayStepper::StepEnd::kDone);
  CHECK(fused(a).heard);
  CHECK(fused(b).heard);
  CHECK(fused(b).samples_fused == 4);
  CHECK(r.stepper->fold_misses(0) == 0);  // real time: events
  CHECK(r.stepper->summary(0).find("not delivered by the radio 1") != std::string::npos);
}
