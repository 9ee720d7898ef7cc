// A whole lockstep mission in one process, without DDS: the clock's ClockConductor,
// the trackers' sensors (sim::TrackerNode), the relay's RelayStepper and the recorder's
// StepCollector + collected_row, wired through in-memory ports on one simulated clock,
// with scripted faults. Each scenario asserts the exact trace rows, what they lack, and
// each role's exit status from the functions the services map their ends with.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "uavrelay/mission/collected_row.hpp"
#include "uavrelay/mission/conductor.hpp"
#include "uavrelay/mission/radio_node.hpp"
#include "uavrelay/mission/recorder_node.hpp"
#include "uavrelay/mission/relay_stepper.hpp"
#include "uavrelay/mission/roles.hpp"
#include "uavrelay/mission/tracker_loop.hpp"
#include "uavrelay/mission/viewer_node.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/sim/run.hpp"
#include "mission_fixture.hpp"

using namespace uavrelay;
using namespace uavrelay::mission;

namespace {

/// The faults of one mission.
struct Script {
  std::map<std::uint32_t, std::set<std::int64_t>> telemetry_lost;  ///< tracker -> steps whose telemetry never reaches the relay
  std::optional<std::int64_t> relay_killed_at;  ///< the relay process dies as this step's tick arrives
  double relay_restarts_after_s = 1.0;          ///< ... and its successor (the launcher's restart) starts this much later
  std::optional<std::int64_t> stop_at;          ///< a STOP command makes this step the last
  std::optional<std::int64_t> abort_at;         ///< an ABORT command comes once everyone flew this step
  std::optional<radio::RadioSettings> radio;    ///< a simulated radio (uavrelay-radio) decides what the relay hears
  std::optional<std::int64_t> radio_killed_at;  ///< the radio process dies as this step's tick arrives (not restarted)
  int relays = 1;                                ///< K (several relays fly the ideal radio)
  std::map<std::size_t, std::set<std::uint32_t>> relay_deaf_to;  ///< relay k (0-based) never hears these trackers
  std::map<std::size_t, std::set<std::size_t>> plans_lost;       ///< relay k (0-based) never hears these relays' plans
  std::set<std::uint32_t> never_start;          ///< trackers whose process never starts
  struct Kill {
    std::int64_t at_step;  ///< the process dies as this step's tick arrives
    double restart_after_s;
  };
  std::map<std::uint32_t, Kill> tracker_killed;
  double step_wall_s = 0.0;  ///< wall time each step takes once its tick went out (0: none)
};

struct Outcome {
  std::vector<sim::TraceRow> rows;
  std::vector<std::string> trace;  ///< the rows as the trace CSV writes them
  std::vector<std::string> view;   ///< the live view's steps (ViewAssembler, fed what the recorder read) as trace lines
  int clock = -1, relay = -1, recorder = -1;
  /// {clock, relay, recorder}: the statuses of the processes left at the end.
  [[nodiscard]] std::vector<int> statuses() const { return {clock, relay, recorder}; }
  std::vector<int> relay_processes;  ///< each relay process's status, in start order (137: killed)
  int radio = -1;                    ///< the radio's status (a mission with a radio; 137: killed)
  std::vector<int> peers;            ///< several relays: relay 2..K's statuses
  ConductorResult conducted;
  std::vector<std::string> lines;  ///< "[clock] ...", "[relay] ..."
  [[nodiscard]] bool said(const std::string& part) const {
    return std::any_of(lines.begin(), lines.end(), [&](const auto& l) { return l.find(part) != std::string::npos; });
  }
};

std::string line_of(const sim::TraceRow& r) {
  std::ostringstream s;
  sim::write_trace_row(s, r);
  return s.str();
}

class Harness final : public ConductorPorts {
 public:
  Harness(const mobility::Trajectory& truth, sim::RunSettings rs, Script script)
      : truth_(truth), rs_(std::move(rs)), script_(std::move(script)),
        timings_(ProtocolTimings::from_lease(2.0, true, truth.step_s)), recorder_io_(*this), recorder_(recorder_io_, recorder_settings()) {
    for (std::size_t i = 0; i < truth_.ids.size(); ++i) {
      trackers_.emplace_back(std::make_unique<TrackerIo>(*this, truth_.ids[i]));
      if (script_.never_start.count(truth_.ids[i]) == 0) start_tracker(i);
    }
    relays_.resize(static_cast<std::size_t>(script_.relays));
    for (std::size_t k = 0; k < relays_.size(); ++k) start_relay(k, std::nullopt);
    if (script_.radio) {
      radio_model_.emplace(rs_.radio);
      radio_ = std::make_unique<RadioNode>(radio_io_, *radio_model_, truth_, timings_.radio_waits_for_relay_s, "relay/state");
    }
  }

  Outcome run() {
    ConductorSettings cs;
    for (auto id : truth_.ids) cs.barrier.participants.push_back(fmt::format("tracker{}", id));
    for (const auto& name : sim::relay_names(script_.relays)) cs.barrier.participants.push_back(name);
    cs.barrier.participants.emplace_back("recorder");
    if (script_.radio) cs.barrier.participants.emplace_back("radio");
    for (const auto& name : cs.barrier.participants) {  // as uavrelay-clock: infrastructure from the role table
      if (const auto role = role_of(name); role && role_spec(*role).infrastructure) cs.barrier.infrastructure.insert(name);
    }
    cs.barrier.lost_after_s = timings_.clock_declares_lost_s;
    cs.barrier.infrastructure_lost_after_s = timings_.clock_declares_infrastructure_lost_s;
    cs.steps = static_cast<std::int64_t>(truth_.steps());
    cs.step_s = truth_.step_s;
    cs.startup_timeout_s = 30.0;
    for (const auto& name : cs.barrier.participants) {
      if (name.rfind("tracker", 0) != 0 || script_.never_start.count(static_cast<std::uint32_t>(std::stoul(name.substr(7)))) == 0) {
        reports_.push_back({name, -1, t_s_});  // ready
      }
    }
    ClockConductor conductor(*this, cs);
    out_.conducted = conductor.run();
    out_.clock = exit_status(out_.conducted, 4);  // (the harness's only stop is ABORT's)
    // The recorder's end: every step up to the last tick, or (the clock gone: its tick
    // source ends with 4) the steps announced, marked.
    const int recorder_end = recorder_.finish(out_.conducted.end == ConductorResult::End::kFinished && !aborted_ ? 0 : 4);
    if (relays_[0]) out_.relay_processes.push_back(relays_[0]->stepper.fold_misses(0));
    for (std::size_t k = 1; k < relays_.size(); ++k) out_.peers.push_back(relays_[k] ? relays_[k]->stepper.fold_misses(0) : -1);
    if (out_.relay_processes.empty()) out_.relay_processes.push_back(-1);
    out_.relay = out_.relay_processes.back();
    if (radio_) out_.radio = radio_->fold(0);
    out_.recorder = recorder_.status(recorder_end);
    for (const auto& v : view_.ready()) out_.view.push_back(line_of(v.row));
    return std::move(out_);
  }

  // The clock's ports.
  bool write_tick(const ConductorTick& tick) override {
    tick_ = tick;
    if (tick.last) last_tick_ = tick.step;
    for (std::size_t i = 0; i < trackers_.size(); ++i) {
      auto& t = *trackers_[i];
      if (const auto kill = script_.tracker_killed.find(t.id); kill != script_.tracker_killed.end() && kill->second.at_step == tick.step) {
        t.process.reset();  // SIGKILL
        t.restart_at_s = t_s_ + kill->second.restart_after_s;
      }
      if (t.process) fly_tracker(i);
    }
    if (relays_[0] && script_.relay_killed_at == tick.step) {  // SIGKILL: no report, no last words
      relays_[0].reset();
      out_.relay_processes.push_back(137);
      restart_at_s_ = t_s_ + script_.relay_restarts_after_s;
    }
    if (radio_ && script_.radio_killed_at == tick.step) {
      radio_.reset();
      out_.radio = 137;
    }
    if (radio_ && radio_->step(tick_of(tick)) == RadioNode::StepEnd::kDone) reports_.push_back({"radio", tick.step, t_s_});
    for (std::size_t k = 0; k < relays_.size(); ++k) {
      if (relays_[k]) fly_relay(k);
    }
    recorder_.on_tick(tick_of(tick));
    poll_recorder();
    advance(script_.step_wall_s);
    if (script_.abort_at == tick.step) aborted_ = true;  // every process stops as on a signal, status 4
    return true;
  }
  void take_reports(std::vector<ConductorReport>& out) override {
    out.insert(out.end(), reports_.begin(), reports_.end());
    reports_.clear();
  }
  void wait(double max_s, std::size_t) override { advance(max_s); }
  double now_s() override { return t_s_; }
  double system_s() override { return t_s_; }
  std::pair<std::uint64_t, std::int64_t> draw_run() override { return {7, 0}; }
  bool stop_requested() override { return aborted_; }
  bool startup_settled() override { return true; }
  void check_peers() override {}
  bool start_commanded() override { return false; }
  bool stop_commanded() override { return script_.stop_at && tick_ && tick_->step + 1 >= *script_.stop_at; }
  void health(ConductorHealth, const std::string&) override {}
  void stepped(std::int64_t) override {}
  void say(ConductorPorts::Level, const std::string& line) override { out_.lines.push_back("[clock] " + line); }

 private:
  // A tracker's ports: its telemetry to the relay (unless the script loses it on the
  // way), its truth to the recorder; the writer's history (TRANSIENT_LOCAL, depth 1 here)
  // for a relay that joins later.
  struct TrackerIo final : TrackerPorts {
    TrackerIo(Harness& harness, std::uint32_t uav) : h(harness), id(uav) {}
    Harness& h;
    std::uint32_t id;
    struct Process {
      SimulatedSensors sensors;
      TrackerLoop loop;
      Process(const mobility::Trajectory& truth, std::size_t index, const sim::RunSettings& rs, TrackerPorts& ports)
          : sensors(truth, index, rs.sensors, rs.seed), loop(sensors, ports) {}
    };
    std::unique_ptr<Process> process;
    std::optional<double> restart_at_s;
    void publish_telemetry(const estimation::TelemetrySample& sample, std::int64_t step) override {
      h.latest_[id] = {id, step, sample};
      if (h.script_.telemetry_lost[id].count(step)) return;
      for (std::size_t k = 0; k < h.relays_.size(); ++k) {
        if (h.relays_[k] && !h.script_.relay_deaf_to[k].count(id)) h.relays_[k]->ports.inbox.push_back(h.latest_[id]);
      }
    }
    void publish_truth(const TruthOut& t) override { h.recorder_io_.in.truth.push_back(TruthIn{id, t.step, t.state.position_m}); }
  };
  void start_tracker(std::size_t i) {
    trackers_[i]->process = std::make_unique<TrackerIo::Process>(truth_, i, rs_, *trackers_[i]);
  }
  void fly_tracker(std::size_t i) {
    trackers_[i]->process->loop.step(tick_->step, tick_->t_s);
    reports_.push_back({fmt::format("tracker{}", trackers_[i]->id), tick_->step, t_s_});
  }

  // The radio's ports: the relay's states in, its decisions out to the relay.
  struct RadioIo final : RadioPorts {
    explicit RadioIo(Harness& harness) : h(harness) {}
    Harness& h;
    std::vector<std::pair<std::int64_t, RadioRelayTrack::Vec2>> states;
    double now_s() override { return h.t_s_; }
    bool stop_requested() override { return false; }
    void take_relay_states(std::vector<std::pair<std::int64_t, RadioRelayTrack::Vec2>>& out) override {
      out.insert(out.end(), states.begin(), states.end());
      states.clear();
    }
    void wait(double max_s) override { h.advance(max_s); }
    bool publish(const RadioDecisionOut& d) override {
      RadioDecisionIn in{d.step, d.uav_ids, {}, {}, {}};
      for (const auto& x : d.deliveries) {
        in.delivered.push_back(x.delivered);
        in.hops.push_back(x.hops);
        in.delay_steps.push_back(x.delay_steps);
      }
      h.decisions_.push_back(std::move(in));
      return true;
    }
    void say(Level, const std::string& line) override { h.out_.lines.push_back("[radio] " + line); }
  };
  static Tick tick_of(const ConductorTick& t) { return {t.step, t.t_s, t.last, t.run_id, t.start_utc_ns}; }

  // The relay's ports: the same simulated clock; its samples as the harness delivers them.
  struct RelayIo final : RelayPorts {
    RelayIo(Harness& harness, std::size_t k) : h(harness), index(k), name(sim::relay_namespace(static_cast<int>(k) + 1, harness.script_.relays)) {}
    Harness& h;
    std::size_t index;
    std::string name;
    std::vector<IncomingSample> inbox;
    std::vector<PlanIn> plans;
    double now_s() override { return h.t_s_; }
    bool stop_requested() override { return false; }
    TickView ticks() override {
      if (!h.tick_) return {};
      return {h.tick_->step, h.tick_->step, h.tick_->t_s, 0};
    }
    void take_telemetry(std::vector<IncomingSample>& out) override {
      out.insert(out.end(), inbox.begin(), inbox.end());
      inbox.clear();
    }
    void take_decisions(std::vector<RadioDecisionIn>& out) override {  // (the radio's topic keeps its history: a restarted relay gets it all)
      for (; decisions_taken < h.decisions_.size(); ++decisions_taken) out.push_back(h.decisions_[decisions_taken]);
    }
    std::size_t decisions_taken = 0;
    void take_peer_plans(std::vector<PlanIn>& out) override {
      out.insert(out.end(), plans.begin(), plans.end());
      plans.clear();
    }
    bool tracker_alive(std::uint32_t id) override {  // (its writer: gone while the process is dead)
      const auto& t = h.trackers_;
      return std::any_of(t.begin(), t.end(), [id](const auto& x) { return x->id == id && x->process; });
    }
    bool peer_alive(std::size_t j) override { return h.relays_.at(j) != nullptr; }
    void wait(double max_s, std::size_t) override { h.advance(max_s); }
    std::optional<mobility::RelayState> own_state(double) override { return std::nullopt; }
    void fly_to(const mobility::RelayState&) override {}
    void publish(const RelayStepOut& o) override {  // to the recorder, the radio and the other relays
      if (index == 0) h.radio_io_.states.emplace_back(o.step, o.relay.state.position_m);
      PlanIn plan{index, o.step, {}};  // its waypoints (none planned: where it will be next), as uavrelay-relay announces them
      if (o.relay.plan) {
        for (const auto& w : o.relay.plan->waypoints) plan.positions_m.push_back(w.position_m);
      } else {
        plan.positions_m.push_back(o.relay.next.position_m);
      }
      for (std::size_t j = 0; j < h.relays_.size(); ++j) {
        if (j != index && h.relays_[j] && !h.script_.plans_lost[j].count(index)) h.relays_[j]->ports.plans.push_back(plan);
      }
      h.recorder_io_.in.states.push_back(RelayStateIn{name, o.step, o.relay.state, static_cast<std::uint32_t>(o.estimates.size()), o.missed_uav_ids,
                                      o.missed_plans});
      for (const auto& e : o.estimates) {
        h.recorder_io_.in.estimates.push_back(EstimateIn{name, o.step, e.uav_id, e.estimate.position_m().head<2>(), e.heard, e.sample_age_s,
                                      e.estimate.velocity_mps().head<2>()});
      }
    }
    void save_airframe(const AirframeRecord& r) override { h.record_ = r; }
    void say(Level, const std::string& line) override { h.out_.lines.push_back("[" + name + "] " + line); }
  };
  struct RelayProcess {
    RelayIo ports;
    RelayStepper stepper;
    RelayProcess(Harness& h, std::size_t k, const RelayStepperSettings& s, std::optional<AirframeRecord> record, const MissionRun& run)
        : ports(h, k), stepper(ports, s, std::move(record), run) {}
  };

  // The recorder's ports: what the trackers and the relay published, its rows out.
  struct RecorderIo final : RecorderPorts {
    explicit RecorderIo(Harness& harness) : h(harness) {}
    Harness& h;
    RecorderInput in;
    double now_s() override { return h.t_s_; }
    bool stop_requested() override { return h.aborted_; }
    int stop_status() override { return 4; }
    void take(RecorderInput& out) override {
      h.show(in);
      std::swap(out, in);
    }
    std::int64_t newest_tick() override { return h.tick_ ? h.tick_->step : -1; }
    void wait(double max_s, std::size_t) override { h.advance(max_s); }
    void write_row(const sim::TraceRow& r) override {
      h.out_.trace.push_back(line_of(r));
      h.out_.rows.push_back(r);
      h.reports_.push_back({"recorder", r.step, h.t_s_});
    }
    void say(Level, const std::string& line) override { h.out_.lines.push_back("[recorder] " + line); }
  };
  RecorderSettings recorder_settings() const {
    RecorderSettings r;
    r.collector.roster = truth_.ids;
    r.collector.relays = sim::relay_names(script_.relays);
    r.collector.wait_s = timings_.recorder_waits_for_relay_s;
    r.collector.telemetry_must_arrive = true;  // lockstep
    r.truth = &truth_;
    r.uncertainty_k_s = rs_.relay.uncertainty_k_s;
    r.range_m = rs_.relay.range_m;
    return r;
  }
  void start_relay(std::size_t k, std::optional<AirframeRecord> record) {
    RelayStepperSettings s;
    s.relay = rs_.relay;
    s.relay.step_s = truth_.step_s;
    s.roster = truth_.ids;
    s.timings = timings_;
    s.radio = script_.radio.has_value();
    s.step_s = truth_.step_s;
    s.relays = static_cast<std::size_t>(script_.relays);
    s.self = k;
    relays_[k] = std::make_unique<RelayProcess>(*this, k, s, std::move(record), MissionRun{0, "1", rs_.seed});
  }
  void fly_relay(std::size_t k) {
    const ConductorTick& t = *tick_;
    const auto end = relays_[k]->stepper.step(tick_of(t));
    if (end == RelayStepper::StepEnd::kDone) reports_.push_back({relays_[k]->ports.name, t.step, t_s_});
    if (end == RelayStepper::StepEnd::kRadioSilent) {  // the relay's process ends (status 4)
      relays_[k].reset();
      out_.relay_processes.push_back(4);
    }
  }
  // Time passes (in someone's wait, or a step's work): restarts come due, the recorder polls.
  void advance(double dt) {
    t_s_ += dt;
    for (std::size_t i = 0; i < trackers_.size(); ++i) {  // a restarted tracker joins at the newest tick
      auto& t = *trackers_[i];
      if (!t.process && t.restart_at_s && t_s_ >= *t.restart_at_s) {
        t.restart_at_s.reset();
        start_tracker(i);
        fly_tracker(i);
      }
    }
    if (!relays_[0] && restart_at_s_ && t_s_ >= *restart_at_s_) {  // the launcher's restart: the airframe's record, the telemetry history
      restart_at_s_.reset();
      start_relay(0, record_);
      for (const auto& [id, s] : latest_) relays_[0]->ports.inbox.push_back(s);
      fly_relay(0);
    }
    poll_recorder();
  }
  // The live view reads what the recorder reads (every writer alive: whole steps only).
  ViewerSettings viewer_settings() const {
    ViewerSettings v;
    v.roster = truth_.ids;
    v.relays = static_cast<std::size_t>(script_.relays);
    v.range_m = rs_.relay.range_m;
    v.step_s = truth_.step_s;
    v.uncertainty_k_s = rs_.relay.uncertainty_k_s;
    return v;
  }
  void show(const RecorderInput& in) {
    const auto relays = sim::relay_names(script_.relays);
    const auto index = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(relays.begin(), relays.end(), name) - relays.begin());
    };
    for (const auto& t : in.truth) view_.offer(t);
    for (const auto& s : in.states) view_.offer(index(s.relay), s);
    for (const auto& e : in.estimates) view_.offer(index(e.relay), e);
    for (const auto& v : view_.ready()) out_.view.push_back(line_of(v.row));
  }
  void poll_recorder() {
    if (!in_recorder_) {  // (the recorder's own waits pass time too)
      in_recorder_ = true;
      (void)recorder_.collect();
      in_recorder_ = false;
    }
  }

  const mobility::Trajectory& truth_;
  sim::RunSettings rs_;
  Script script_;
  ProtocolTimings timings_;
  std::vector<std::unique_ptr<TrackerIo>> trackers_;
  std::map<std::uint32_t, IncomingSample> latest_;
  RecorderIo recorder_io_;
  RecorderNode recorder_;
  ViewAssembler view_{viewer_settings()};
  bool in_recorder_ = false;
  bool aborted_ = false;
  std::vector<std::unique_ptr<RelayProcess>> relays_;  ///< [k]: relay k + 1 (nullptr: its process is dead)
  std::vector<RadioDecisionIn> decisions_;
  RadioIo radio_io_{*this};
  std::optional<radio::Radio> radio_model_;
  std::unique_ptr<RadioNode> radio_;
  std::optional<AirframeRecord> record_;
  std::optional<double> restart_at_s_;
  std::optional<ConductorTick> tick_;
  std::optional<std::int64_t> last_tick_;
  std::vector<ConductorReport> reports_;
  double t_s_ = 1000.0;
  Outcome out_;
};

// The mission of `steps` steps flown with `script`, and what the in-process engine records for it.
struct Flown {
  mobility::Trajectory truth;
  sim::RunSettings rs = test::hybrid_settings();
  Outcome out;
  std::vector<sim::TraceRow> in_process;
  std::vector<std::string> expected;  ///< in_process as trace lines
  Flown(int steps, const Script& script) : truth(test::short_scenario(steps)) {
    rs.fleet.relays = script.relays;
    if (script.radio) {  // as config::run_settings: the run's range, a stream of its own
      rs.radio = *script.radio;
      rs.radio.range_m = rs.relay.range_m;
    }
    out = Harness(truth, rs, script).run();
    in_process = sim::run_online(truth, rs).rows;
    for (const auto& r : in_process) expected.push_back(line_of(r));
  }
};

// The first `n` rows are the in-process run's, byte for byte.
void check_in_process_prefix(const Flown& f, std::size_t n) {
  REQUIRE(f.out.trace.size() >= n);
  for (std::size_t k = 0; k < n; ++k) {
    INFO("step " << k);
    CHECK(f.out.trace[k] == f.expected[k]);
  }
}

// Every row complete but row `marked`, which lacks tracker `id`'s telemetry (the relay
// fused that step without it); the rows before it are the in-process run's.
void check_only_telemetry_marked(const Flown& f, std::size_t steps, std::size_t marked, std::uint32_t id) {
  REQUIRE(f.out.rows.size() == steps);
  for (std::size_t k = 0; k < steps; ++k) {
    INFO("step " << k);
    CHECK(f.out.rows[k].missing == (k == marked ? std::vector<std::string>{fmt::format("relay_telemetry{}", id)} : std::vector<std::string>{}));
  }
  check_in_process_prefix(f, marked);
}

}  // namespace

TEST_CASE("mission harness: a complete lockstep mission records the in-process trace byte for byte, every role 0, and the live view draws the same rows", "[mission][harness]") {
  const Flown f(30, {});
  CHECK(f.out.trace == f.expected);
  CHECK(f.out.view == f.expected);
  CHECK(f.out.conducted.steps_ticked == 30);
  CHECK(f.out.conducted.ever_lost.empty());
  CHECK(f.out.statuses() == std::vector<int>{0, 0, 0});  // clock, relay, recorder
  CHECK(f.out.relay_processes == std::vector<int>{0});
}

TEST_CASE("mission harness: telemetry lost on the way marks exactly its step, relay and recorder 3, clock 0", "[mission][harness]") {
  const std::uint32_t id = test::short_scenario(1).ids[1];
  Script script;
  script.telemetry_lost[id] = {5};
  const Flown f(12, script);
  const auto& out = f.out;
  check_only_telemetry_marked(f, 12, 5, id);
  CHECK(out.trace[5] != f.expected[5]);
  CHECK_FALSE(out.rows[5].heard[1]);
  CHECK(out.rows[6].heard[1]);  // heard again from the next step
  CHECK(out.said(fmt::format("[relay] tracker {} silent for 2.000 s at step 5", id)));
  CHECK(out.said(fmt::format("[relay] tracker {} is back (step 6)", id)));
  CHECK(out.statuses() == std::vector<int>{0, 3, 3});  // clock, relay, recorder; everyone reported every step
}

TEST_CASE("mission harness: a relay killed at step 8 and restarted resumes where its airframe is, every row complete", "[mission][harness]") {
  Script script;
  script.relay_killed_at = 8;
  script.relay_restarts_after_s = 1.0;  // within the recorder's wait and the clock's
  const Flown f(16, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 16);
  check_in_process_prefix(f, 8);
  for (const auto& r : out.rows) CHECK(r.missing.empty());
  // The successor flies step 8 from the record of step 7's command: where the engine's relay is.
  CHECK(out.rows[8].relay.position_m == f.in_process[8].relay.position_m);
  CHECK(out.rows[8].relay.heading_rad == f.in_process[8].relay.heading_rad);
  CHECK(out.said("[relay] resuming at step 8 from the airframe's record of step 7 (the step after the record)"));
  CHECK(out.relay_processes == std::vector<int>{137, 0});
  CHECK(out.clock == 0);
  CHECK(out.recorder == 0);
}

TEST_CASE("mission harness: a relay that stays dead past the clock's wait: the clock goes on without it, rows marked, 3", "[mission][harness]") {
  Script script;
  script.relay_killed_at = 4;
  script.relay_restarts_after_s = 1e9;  // never
  const Flown f(10, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 10);
  for (std::size_t k = 0; k < 10; ++k) {
    INFO("step " << k);
    CHECK(out.rows[k].missing == (k < 4 ? std::vector<std::string>{} : std::vector<std::string>{"relay_state"}));  // (its estimates are counted by the state)
  }
  CHECK(out.rows[9].relay.position_m == out.rows[3].relay.position_m);  // one relay: its last state held
  CHECK(out.conducted.ever_lost == std::vector<std::string>{"relay"});
  CHECK(out.said("[clock] relay silent for 6.0 s at step 4: going on without it"));
  CHECK(out.clock == 3);
  CHECK(out.recorder == 3);
  CHECK(out.relay_processes == std::vector<int>{137});
}

TEST_CASE("mission harness: STOP at step 6 ends every role normally with the in-process rows up to it", "[mission][harness]") {
  Script script;
  script.stop_at = 6;
  const Flown f(20, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 7);
  check_in_process_prefix(f, 7);
  CHECK(out.conducted.stopped_by_command);
  CHECK(out.conducted.steps_ticked == 7);
  CHECK(out.said("[clock] STOP: step 6 is the last of 20"));
  CHECK(out.statuses() == std::vector<int>{0, 0, 0});  // clock, relay, recorder
}

TEST_CASE("mission harness: a tracker that never starts: the clock aborts at its start-up timeout, nothing recorded", "[mission][harness]") {
  const std::uint32_t id = test::short_scenario(1).ids[2];
  Script script;
  script.never_start = {id};
  const Flown f(10, script);
  CHECK(f.out.conducted.end == ConductorResult::End::kAborted);
  CHECK(f.out.said(fmt::format("[clock] participants not ready after 30 s: tracker{}; aborting", id)));
  CHECK(f.out.rows.empty());
  CHECK(f.out.clock == 4);
}

TEST_CASE("mission harness: a tracker killed at step 4 and restarted at once: one step lacks its telemetry, the clock never lost it", "[mission][harness]") {
  const std::uint32_t id = test::short_scenario(1).ids[1];
  Script script;
  script.tracker_killed[id] = {4, 1.0};  // back within the recorder's wait and the clock's
  const Flown f(12, script);
  const auto& out = f.out;
  // Its truth of step 4 came (late, from the new process); its telemetry was not there when the relay fused step 4.
  check_only_telemetry_marked(f, 12, 4, id);
  CHECK(out.said(fmt::format("[relay] tracker {} left (liveliness lost) at step 4", id)));  // its writer went with it: not waited for
  CHECK(out.said(fmt::format("[relay] tracker {} is back (step 4)", id)));
  CHECK(out.statuses() == std::vector<int>{0, 3, 3});  // clock, relay, recorder
}

TEST_CASE("mission harness: a tracker dead longer than the clock's wait: marked until it is back, every role says so", "[mission][harness]") {
  const std::uint32_t id = test::short_scenario(1).ids[1];
  Script script;
  script.tracker_killed[id] = {4, 9.0};
  script.step_wall_s = 0.1;  // the mission goes on at 10 steps/s without it
  const Flown f(60, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 60);
  // The step it is back at, as the clock says it.
  const std::string back = fmt::format("[clock] tracker{} is back (step ", id);
  const auto line = std::find_if(out.lines.begin(), out.lines.end(), [&](const auto& l) { return l.rfind(back, 0) == 0; });
  REQUIRE(line != out.lines.end());
  const auto b = static_cast<std::size_t>(std::stol(line->substr(back.size())));
  // Killed at wall +0 of step 4, lost at +6 s, then 10 steps a second: back 3 s later, about step 34.
  CHECK(b > 30);
  CHECK(b < 40);
  for (std::size_t k = 0; k < 60; ++k) {
    INFO("step " << k);
    const std::vector<std::string> both{fmt::format("relay_telemetry{}", id), fmt::format("truth{}", id)};
    // (the step it rejoins at, b, it flies after the relay fused it and the recorder wrote it: marked too)
    CHECK(out.rows[k].missing == (k >= 4 && k <= b ? both : std::vector<std::string>{}));
  }
  CHECK(out.said(fmt::format("[clock] tracker{} silent for 6.0 s at step 4: going on without it", id)));
  CHECK(out.said(fmt::format("[relay] tracker {} is back (step {})", id, b)));
  CHECK(out.conducted.ever_lost == std::vector<std::string>{fmt::format("tracker{}", id)});
  CHECK(out.statuses() == std::vector<int>{3, 3, 3});  // clock, relay, recorder
}

TEST_CASE("mission harness: with the disk radio (loss, two steps per hop) the mission records the in-process trace byte for byte", "[mission][harness]") {
  Script script;
  radio::RadioSettings disk;
  disk.kind = radio::RadioKind::kDisk;
  disk.link_loss = 0.2;
  disk.per_hop_delay_steps = 2;
  disk.seed = 11;
  script.radio = disk;
  const Flown f(40, script);
  CHECK(f.out.trace == f.expected);
  CHECK(f.out.view == f.expected);
  // The radio decided something: some sample was lost, some delayed (the trace's heard).
  long unheard = 0;
  for (const auto& r : f.in_process) unheard += std::count(r.heard.begin(), r.heard.end(), false);
  CHECK(unheard > 0);
  CHECK(f.out.statuses() == std::vector<int>{0, 0, 0});  // clock, relay, recorder
  CHECK(f.out.radio == 0);
}

TEST_CASE("mission harness: the radio killed at step 6: the relay waits its radio wait and ends, the clock aborts without it", "[mission][harness]") {
  Script script;
  radio::RadioSettings disk;
  disk.kind = radio::RadioKind::kDisk;
  script.radio = disk;
  script.radio_killed_at = 6;
  const Flown f(20, script);
  const auto& out = f.out;
  // The recorder ends with the clock (its tick source: the clock lost, 4) and still writes
  // the step announced last, marked.
  REQUIRE(out.rows.size() == 7);
  check_in_process_prefix(f, 6);
  CHECK(out.rows[6].missing == std::vector<std::string>{"relay_state"});
  CHECK(out.recorder == 4);
  CHECK(out.said("[relay] step 6: no decision from the simulated radio"));
  CHECK(out.said("[clock] radio lost at step 6: the relay cannot know what it hears; aborting"));
  CHECK(out.conducted.end == ConductorResult::End::kAborted);
  CHECK(out.clock == 4);
  CHECK(out.relay_processes == std::vector<int>{4});
  CHECK(out.radio == 137);
}

TEST_CASE("mission harness: two relays exchanging plans record the in-process fleet trace byte for byte", "[mission][harness][fleet]") {
  Script script;
  script.relays = 2;
  const Flown f(30, script);
  CHECK(f.out.trace == f.expected);
  CHECK(f.out.view == f.expected);  // the live view's rows: the same function
  CHECK(f.out.statuses() == std::vector<int>{0, 0, 0});  // clock, relay 1, recorder
  CHECK(f.out.peers == std::vector<int>{0});
}

TEST_CASE("mission harness: two relays, relay 2 deaf to a tracker: every step incomplete naming both, relay 2 exits 3", "[mission][harness][fleet]") {
  const std::uint32_t id = test::short_scenario(1).ids[2];
  Script script;
  script.relays = 2;
  script.relay_deaf_to[1] = {id};
  const Flown f(12, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 12);
  for (std::size_t k = 0; k < 12; ++k) {
    INFO("step " << k);
    CHECK(out.rows[k].missing == std::vector<std::string>{fmt::format("relay2_telemetry{}", id)});
  }
  CHECK(out.said(fmt::format("[relay2] tracker {} silent for 2.000 s at step 0", id)));
  CHECK(out.said(fmt::format("[relay2] telemetry missed at 12 steps: tracker {} at 12 steps (lockstep: those steps are incomplete)", id)));
  CHECK(out.statuses() == std::vector<int>{0, 0, 3});  // clock, relay 1, recorder
  CHECK(out.peers == std::vector<int>{3});
}

TEST_CASE("mission harness: two relays, relay 1 never hears relay 2's plans: every step after the first marked, relay 1 exits 3", "[mission][harness][fleet]") {
  Script script;
  script.relays = 2;
  script.plans_lost[0] = {1};
  const Flown f(10, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 10);
  for (std::size_t k = 0; k < 10; ++k) {
    INFO("step " << k);
    // (step 0 plans with no peer's plan: there is none yet)
    CHECK(out.rows[k].missing == (k == 0 ? std::vector<std::string>{} : std::vector<std::string>{"relay2_plan"}));
    CHECK(out.rows[k].plans_missed == (k == 0 ? 0 : 1));
  }
  CHECK(out.said("[relay1] relay2 silent for 2.000 s at step 1: planning without it, its airframe loiters"));
  CHECK(out.statuses() == std::vector<int>{0, 3, 3});  // clock, relay 1, recorder
  CHECK(out.peers == std::vector<int>{0});
}

TEST_CASE("mission harness: ABORT after step 5: the clock stops ticking, clock and recorder end with 4, the rows flown are kept", "[mission][harness]") {
  Script script;
  script.abort_at = 5;
  const Flown f(20, script);
  const auto& out = f.out;
  CHECK(out.conducted.end == ConductorResult::End::kSignalled);
  CHECK(out.conducted.steps_ticked == 6);
  REQUIRE(out.rows.size() == 6);  // every step the clock announced: all flown, complete
  check_in_process_prefix(f, 6);
  CHECK(out.clock == 4);
  CHECK(out.recorder == 4);
}
