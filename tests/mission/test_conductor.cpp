#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "uavrelay/mission/conductor.hpp"

using namespace uavrelay::mission;
using Catch::Matchers::Contains;
using End = ConductorResult::End;

namespace {
// In-memory ports with simulated time: wait() advances the clock by its timeout; every
// participant not silenced reports a step as soon as its tick goes out (lockstep) and
// announces ready at the start.
class FakePorts final : public ConductorPorts {
 public:
  explicit FakePorts(std::vector<std::string> participants) : participants_(std::move(participants)) {
    for (const auto& p : participants_) queue_.push_back({p, -1, 0.0});
  }
  std::map<std::string, std::int64_t> silent_from;  ///< participant -> first step it does not report
  std::set<std::string> never_ready;
  std::int64_t stop_at_step = -1;  ///< a STOP command arrives with this tick
  double start_command_at_s = -1.0;
  std::vector<ConductorTick> ticks;
  std::vector<double> tick_times;
  std::string log;

  bool write_tick(const ConductorTick& t) override {
    ticks.push_back(t);
    tick_times.push_back(now_);
    for (const auto& p : participants_) {
      const auto s = silent_from.find(p);
      if (s == silent_from.end() || t.step < s->second) queue_.push_back({p, t.step, now_});
    }
    return true;
  }
  void take_reports(std::vector<ConductorReport>& out) override {
    for (auto& r : queue_) {
      if (r.step == -1 && never_ready.count(r.participant) != 0) continue;
      out.push_back(r);
    }
    queue_.clear();
  }
  void wait(double max_s, std::size_t) override { now_ += std::max(max_s, 1e-3); }
  double now_s() override { return now_; }
  double system_s() override { return now_; }
  std::pair<std::uint64_t, std::int64_t> draw_run() override { return {0x1234, 1'700'000'000'000'000'000}; }
  bool stop_requested() override { return false; }
  bool startup_settled() override { return true; }
  void check_peers() override {}
  bool start_commanded() override { return start_command_at_s >= 0.0 && now_ >= start_command_at_s; }
  bool stop_commanded() override { return stop_at_step >= 0 && !ticks.empty() && ticks.size() >= static_cast<std::size_t>(stop_at_step); }
  void health(ConductorHealth, const std::string&) override {}
  void stepped(std::int64_t) override {}
  void say(Level level, const std::string& line) override {
    log += (level == Level::kError ? "error: " : level == Level::kWarning ? "warn: " : "") + line + "\n";
  }

 private:
  std::vector<std::string> participants_;
  std::vector<ConductorReport> queue_;
  double now_ = 0.0;
};

ConductorSettings settings(std::int64_t steps, bool lockstep = true) {
  ConductorSettings s;
  s.barrier.participants = {"recorder", "relay", "tracker1", "tracker2"};
  s.barrier.infrastructure = {"recorder"};
  s.barrier.lost_after_s = 6.0;
  s.barrier.infrastructure_lost_after_s = 12.0;
  s.barrier.window = 1;
  s.steps = steps;
  s.step_s = 2.0;
  s.lockstep = lockstep;
  s.period_s = 0.5;
  s.startup_timeout_s = 60.0;
  return s;
}
}  // namespace

TEST_CASE("clock conductor: lockstep ticks every step once all reported, the last one marked, the run's identity in each",
          "[mission]") {
  FakePorts ports(settings(20).barrier.participants);
  ClockConductor c(ports, settings(20));
  const ConductorResult r = c.run();
  REQUIRE(r.end == End::kFinished);
  REQUIRE(r.steps_ticked == 20);
  REQUIRE(r.ever_lost.empty());
  REQUIRE(ports.ticks.size() == 20);
  for (std::size_t k = 0; k < 20; ++k) {
    REQUIRE(ports.ticks[k].step == static_cast<std::int64_t>(k));
    REQUIRE(ports.ticks[k].t_s == 2.0 * static_cast<double>(k));
    REQUIRE(ports.ticks[k].last == (k == 19));
    REQUIRE(ports.ticks[k].run_id == 0x1234);
  }
  REQUIRE_THAT(ports.log, Contains("4 participants ready after 0.0 s; 20 steps of 2 s, lockstep"));
}

TEST_CASE("clock conductor: STOP makes the current step the last, a silent UAV is lost and flown without, a silent recorder aborts",
          "[mission]") {
  {
    FakePorts ports(settings(50).barrier.participants);
    ports.stop_at_step = 6;  // arrives while tick 5 is out
    const ConductorResult r = ClockConductor(ports, settings(50)).run();
    REQUIRE(r.end == End::kFinished);
    REQUIRE(r.stopped_by_command);
    REQUIRE(r.steps_ticked == static_cast<std::int64_t>(ports.ticks.size()));
    REQUIRE(ports.ticks.back().last);
    REQUIRE(ports.ticks.size() == 7);
    REQUIRE_THAT(ports.log, Contains("STOP: step 6 is the last of 50"));
  }
  {
    FakePorts ports(settings(10).barrier.participants);
    ports.silent_from["tracker1"] = 3;
    const ConductorResult r = ClockConductor(ports, settings(10)).run();
    REQUIRE(r.end == End::kFinished);
    REQUIRE(r.steps_ticked == 10);
    REQUIRE(r.ever_lost == std::vector<std::string>{"tracker1"});
    REQUIRE_THAT(ports.log, Contains("warn: tracker1 silent for 6.0 s at step 3: going on without it"));
    // Step 4 went out once tracker 1 was lost: 6 s after tick 3.
    REQUIRE(ports.tick_times[4] - ports.tick_times[3] == Approx(6.0).margin(0.05));
  }
  {
    FakePorts ports(settings(10).barrier.participants);
    ports.silent_from["recorder"] = 4;
    const ConductorResult r = ClockConductor(ports, settings(10)).run();
    REQUIRE(r.end == End::kAborted);
    REQUIRE(r.steps_ticked == 5);
    REQUIRE_THAT(ports.log, Contains("error: recorder lost at step 4: nothing would be recorded; aborting"));
  }
}

TEST_CASE("clock conductor: start-up waits for everyone (and START when asked), real time ticks on the wall clock", "[mission]") {
  {
    FakePorts ports(settings(5).barrier.participants);
    ports.never_ready = {"tracker2"};
    const ConductorResult r = ClockConductor(ports, settings(5)).run();
    REQUIRE(r.end == End::kAborted);
    REQUIRE(ports.ticks.empty());
    REQUIRE_THAT(ports.log, Contains("error: participants not ready after 60 s: tracker2; aborting"));
    // Meanwhile, every 10 s, whom it waits for (a stalled start is never silent).
    REQUIRE_THAT(ports.log, Contains("3 of 4 participants ready after 10 s; waiting for tracker2"));
    REQUIRE_THAT(ports.log, Contains("3 of 4 participants ready after 50 s; waiting for tracker2"));
  }
  {
    ConductorSettings s = settings(5);
    s.start_on_command = true;
    FakePorts ports(s.barrier.participants);
    ports.start_command_at_s = 30.0;
    const ConductorResult r = ClockConductor(ports, s).run();
    REQUIRE(r.end == End::kFinished);
    REQUIRE(ports.tick_times.front() >= 30.0);
    REQUIRE_THAT(ports.log, Contains("everyone is ready: waiting for a START command"));
  }
  {
    // Real time at 0.5 s per step: ticks on the wall clock, whoever reports.
    ConductorSettings s = settings(8, false);
    FakePorts ports(s.barrier.participants);
    ports.silent_from["relay"] = 0;
    const ConductorResult r = ClockConductor(ports, s).run();
    REQUIRE(r.end == End::kFinished);
    REQUIRE(ports.ticks.size() == 8);
    for (std::size_t k = 1; k < 8; ++k) REQUIRE(ports.tick_times[k] - ports.tick_times[0] == Approx(0.5 * static_cast<double>(k)).margin(0.06));
    REQUIRE_THAT(ports.log, Contains("real time x1"));
  }
}

TEST_CASE("conductor: a finished mission's last lines give the rate, each stage's timing and, warned, whom it went on without", "[mission][conductor]") {
  ConductorResult r;
  r.steps_ticked = 100;
  r.elapsed_s = 4.0;
  r.timing = {{"trackers", 100, 1.25, 2.5, 3.0, 1.5}, {"tick interval", 99, 40.0, 41.0, 42.5, 40.25}};
  r.ever_lost = {"tracker3", "radio"};
  const auto lines = finish_lines(r);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == std::pair{LogLevel::kInfo, std::string("finished 100 steps in 4.00 s wall (25 steps/s)")});
  CHECK(lines[1].second == "step timing: trackers 1.250 ms median, 2.500 p90, 3.000 p99, 1.500 mean over 100 steps (from the tick to the last report of that kind)");
  CHECK(lines[2].second == "step timing: tick interval 40.000 ms median, 41.000 p90, 42.500 p99, 40.250 mean over 99 steps");
  CHECK(lines[3] == std::pair{LogLevel::kWarning, std::string("went on without tracker3, radio at some steps: completed with incomplete steps")});
  r.ever_lost.clear();
  r.timing.clear();
  CHECK(finish_lines(r).size() == 1);
  CHECK(exit_status(r, 130) == 0);
}
