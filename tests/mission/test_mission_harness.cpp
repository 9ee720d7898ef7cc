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
  int relays = 1;                                ///< K
  std::map<std::size_t, std::set<std::uint32_t>> relay_deaf_to;  ///< relay k (0-based) never hears these trackers
  std::map<std::size_t, std::set<std::size_t>> plans_lost;       ///< relay k (0-based) never hears these relays' plans
  std::set<std::uint32_t> never_start;          ///< trackers whose process never starts
  struct Kill {
    std::int64_t at_step;  ///< the process dies as this step's tick arrives
    double restart_after_s;
  };
  std::map<std::uint32_t, Kill> tracker_killed;
  std::map<std::uint32_t, Kill> tracker_paused;  ///< SIGSTOP as this step's tick arrives, SIGCONT `restart_after_s` later
  std::optional<std::int64_t> radio_refuses_at;  ///< the middleware refuses the radio's decision of this step
  struct Pause {
    std::int64_t before_step;  ///< the clock process is stopped (SIGSTOP) before it ticks this step
    double for_s;              ///< ... and continued (SIGCONT) this much later
  };
  std::optional<Pause> clock_paused;
  struct LatePlan {
    std::size_t from;  ///< relay (0-based) whose plan of `step` reaches the others `delay_s` late
    std::int64_t step;
    double delay_s;
  };
  std::optional<LatePlan> plan_late;
  double step_wall_s = 0.0;  ///< wall time each step takes once its tick went out (0: none)
  std::optional<std::int64_t> clock_killed_at;  ///< the clock process dies (SIGKILL) instead of ticking this step
  std::optional<std::int64_t> tick_refused_at;  ///< the middleware refuses this step's tick (the clock ends with 1)
  std::optional<std::int64_t> signal_at;        ///< SIGTERM to every process once everyone flew this step (Ctrl-C to the launcher)
};

struct Outcome {
  std::vector<sim::TraceRow> rows;
  std::vector<std::string> trace;  ///< the rows as the trace CSV writes them
  std::vector<std::string> view;   ///< the live view's steps (ViewAssembler, fed what the recorder read) as trace lines
  int clock = -1, relay = -1, recorder = -1;
  std::vector<int> trackers;  ///< each tracker's last process's status, roster order (137: killed; -1: never started)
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
      decisions_.resize(relays_.size());
      std::vector<std::string> topics;
      for (const auto& name : sim::relay_names(script_.relays)) topics.push_back(name + "/state");
      radio_ = std::make_unique<RadioNode>(radio_io_, *radio_model_, truth_, timings_.radio_waits_for_relay_s, topics,
                                           rs_.fleet.dies_at_step);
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
    try {
      out_.conducted = conductor.run();
      out_.clock = exit_status(out_.conducted, signal_status_);
    } catch (const ClockKilled&) {
      out_.clock = 137;
    }
    // Every other process ends as its tick source says (mission::follow_status): the last
    // tick came, the clock is gone, or a signal. The recorder's end: every step up to the
    // last tick, or the steps announced, marked.
    const int recorder_end = recorder_.finish(follow_status(end_of(recorder_ticks_), 0, false, signal_status_));
    const auto follower_status = [&](TickFollower& f) { return follow_status(end_of(f), f.gaps(), true, signal_status_); };
    for (auto& t : trackers_) {
      if (t->process) t->status = follower_status(t->process->ticks);
      out_.trackers.push_back(t->status);
    }
    if (relays_[0]) out_.relay_processes.push_back(relays_[0]->stepper.fold_misses(follower_status(relays_[0]->ticks)));
    for (std::size_t k = 1; k < relays_.size(); ++k) {
      out_.peers.push_back(relays_[k] ? relays_[k]->stepper.fold_misses(follower_status(relays_[k]->ticks)) : -1);
    }
    if (out_.relay_processes.empty()) out_.relay_processes.push_back(-1);
    out_.relay = out_.relay_processes.back();
    if (radio_) out_.radio = radio_->fold(follower_status(radio_ticks_));
    out_.recorder = recorder_.status(recorder_end);
    for (const auto& v : view_.ready()) out_.view.push_back(line_of(v.row));
    return std::move(out_);
  }

  // The clock's ports.
  bool write_tick(const ConductorTick& tick) override {
    if (script_.clock_killed_at == tick.step) throw ClockKilled{};
    if (script_.tick_refused_at == tick.step) return false;
    if (script_.clock_paused && script_.clock_paused->before_step == tick.step) {  // stopped: its liveliness lapses, no tick
      clock_alive_ = false;
      for (double w = 0.0; w < script_.clock_paused->for_s; w += 0.25) advance(0.25);
      clock_alive_ = true;
    }
    tick_ = tick;
    history_.push_back(tick_of(tick));  // the clock's writer keeps the last four (KEEP_LAST 4)
    if (history_.size() > 4) history_.erase(history_.begin());
    for (auto& t : trackers_) {
      if (const auto pause = script_.tracker_paused.find(t->id); pause != script_.tracker_paused.end() && pause->second.at_step == tick.step) {
        t->resume_at_s = t_s_ + pause->second.restart_after_s;
      }
      if (t->process && !t->resume_at_s) t->process->ticks.offer(tick_of(tick), t_s_);
    }
    for (auto& r : relays_) {
      if (r) r->ticks.offer(tick_of(tick), t_s_);
    }
    recorder_ticks_.offer(tick_of(tick), t_s_);
    if (radio_) radio_ticks_.offer(tick_of(tick), t_s_);
    follow_ticks();
    if (tick.last) last_tick_ = tick.step;
    for (std::size_t i = 0; i < trackers_.size(); ++i) {
      auto& t = *trackers_[i];
      if (const auto kill = script_.tracker_killed.find(t.id); kill != script_.tracker_killed.end() && kill->second.at_step == tick.step) {
        t.process.reset();  // SIGKILL
        t.status = 137;
        t.restart_at_s = t_s_ + kill->second.restart_after_s;
      }
      if (t.process && !t.resume_at_s) fly_tracker(i, tick_of(tick));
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
    if (radio_) {
      switch (radio_->step(tick_of(tick))) {
        case RadioNode::StepEnd::kDone: reports_.push_back({"radio", tick.step, t_s_}); break;
        case RadioNode::StepEnd::kRefused: out_.radio = 1; radio_.reset(); break;  // its process ends (uavrelay-radio's mapping)
        case RadioNode::StepEnd::kNoRelayState: out_.radio = 4; radio_.reset(); break;
        case RadioNode::StepEnd::kSignalled: break;
      }
    }
    for (std::size_t k = 0; k < relays_.size(); ++k) {
      if (relays_[k]) fly_relay(k);
    }
    recorder_.on_tick(tick_of(tick));
    poll_recorder();
    advance(script_.step_wall_s);
    if (script_.abort_at == tick.step) signal_status_ = 4;  // every process stops as on a signal, status 4
    if (script_.signal_at == tick.step) signal_status_ = 128 + 15;  // SIGTERM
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
  bool stop_requested() override { return signal_status_ != 0; }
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
      TickFollower ticks;  ///< its tick source's view of the clock (its exit status)
      Process(const mobility::Trajectory& truth, std::size_t index, const sim::RunSettings& rs, TrackerPorts& ports, TickFollower f)
          : sensors(truth, index, rs.sensors, rs.seed), loop(sensors, ports), ticks(std::move(f)) {}
    };
    std::unique_ptr<Process> process;
    std::optional<double> restart_at_s;
    std::optional<double> resume_at_s;  ///< paused (SIGSTOP) until then
    int status = -1;  ///< its last process's exit status (137: killed; -1: none ended yet)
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
    trackers_[i]->process = std::make_unique<TrackerIo::Process>(truth_, i, rs_, *trackers_[i], follower());
    if (tick_) trackers_[i]->process->ticks.offer(tick_of(*tick_), t_s_);  // the clock's history: its newest tick
  }
  void fly_tracker(std::size_t i, const Tick& tick) {
    trackers_[i]->process->loop.step(tick.step, tick.t_s);
    reports_.push_back({fmt::format("tracker{}", trackers_[i]->id), tick.step, t_s_});
  }

  // The radio's ports: the relay's states in, its decisions out to the relay.
  struct RadioIo final : RadioPorts {
    explicit RadioIo(Harness& harness) : h(harness) {}
    Harness& h;
    std::vector<RadioRelayStateIn> states;
    double now_s() override { return h.t_s_; }
    bool stop_requested() override { return false; }
    void take_relay_states(std::vector<RadioRelayStateIn>& out) override {
      out.insert(out.end(), states.begin(), states.end());
      states.clear();
    }
    void wait(double max_s) override { h.advance(max_s); }
    bool publish(const RadioDecisionOut& d) override {
      if (h.script_.radio_refuses_at == d.step) return false;
      RadioDecisionIn in{d.step, d.uav_ids, {}, {}, {}};
      for (const auto& x : d.deliveries) {
        in.delivered.push_back(x.delivered);
        in.hops.push_back(x.hops);
        in.delay_steps.push_back(x.delay_steps);
      }
      h.decisions_.at(d.relay).push_back(std::move(in));
      return true;
    }
    void say(Level, const std::string& line) override { h.out_.lines.push_back("[radio] " + line); }
  };
  static Tick tick_of(const ConductorTick& t) { return {t.step, t.t_s, t.last, t.run_id, t.start_utc_ns}; }
  struct ClockKilled {};
  // A process's tick source (as services::TickSource: the clock lost after the
  // follower's wait), created now.
  TickFollower follower() const {
    FollowerSettings f;
    f.clock_lost_after_s = timings_.follower_declares_clock_lost_s;
    return TickFollower(f, t_s_);
  }
  // How a process's tick source ends after the clock's end: every tick it was given
  // handed out, then the last tick's end, or (the clock's process gone) the clock lost
  // once not alive for the follower's wait, polled as the wait loop polls.
  FollowEnd end_of(TickFollower& f) const {
    if (signal_status_ != 0) return FollowEnd::kSignalled;
    for (double t = t_s_; t < t_s_ + 1000.0; t += 0.25) {
      for (;;) {
        const FollowerNext n = f.poll(t, false);
        if (n.event == FollowerEvent::kFinished) return FollowEnd::kFinished;
        if (n.event == FollowerEvent::kClockLost) return FollowEnd::kClockLost;
        if (n.event != FollowerEvent::kTick) break;
      }
    }
    throw std::logic_error("a tick source that never ends");
  }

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
      if (h.decisions_.empty()) return;  // (no radio)
      const auto& mine = h.decisions_.at(index);  // (its own radio topic)
      for (; decisions_taken < mine.size(); ++decisions_taken) out.push_back(mine[decisions_taken]);
    }
    std::size_t decisions_taken = 0;
    void take_peer_plans(std::vector<PlanIn>& out) override {
      out.insert(out.end(), plans.begin(), plans.end());
      plans.clear();
    }
    bool tracker_alive(std::uint32_t id) override {  // (its writer: gone while the process is dead or stopped)
      const auto& t = h.trackers_;
      return std::any_of(t.begin(), t.end(), [id](const auto& x) { return x->id == id && x->process && !x->resume_at_s; });
    }
    bool peer_alive(std::size_t j) override { return h.relays_.at(j) != nullptr; }
    void wait(double max_s, std::size_t) override { h.advance(max_s); }
    std::optional<mobility::RelayState> own_state(double) override { return std::nullopt; }
    void fly_to(const mobility::RelayState&) override {}
    void publish(const RelayStepOut& o) override {  // to the recorder, the radio and the other relays
      h.radio_io_.states.push_back({index, o.step, o.relay.state.position_m});
      PlanIn plan{index, o.step, {}};  // its waypoints (none planned: where it will be next), as uavrelay-relay announces them
      if (o.relay.plan) {
        for (const auto& w : o.relay.plan->waypoints) plan.positions_m.push_back(w.position_m);
      } else {
        plan.positions_m.push_back(o.relay.next.position_m);
      }
      const auto& late = h.script_.plan_late;
      for (std::size_t j = 0; j < h.relays_.size(); ++j) {
        if (j == index || !h.relays_[j] || h.script_.plans_lost[j].count(index)) continue;
        if (late && late->from == index && late->step == o.step) {
          h.late_plans_.push_back({h.t_s_ + late->delay_s, j, plan});
        } else {
          h.relays_[j]->ports.plans.push_back(plan);
        }
      }
      h.recorder_io_.in.states.push_back(RelayStateIn{name, o.step, o.relay.state, static_cast<std::uint32_t>(o.estimates.size()), o.missed_uav_ids,
                                      o.missed_plans});
      for (const auto& e : o.estimates) {
        h.recorder_io_.in.estimates.push_back(EstimateIn{name, o.step, e.uav_id, e.estimate.position_m().head<2>(), e.heard, e.sample_age_s,
                                      e.estimate.velocity_mps().head<2>()});
      }
    }
    void save_airframe(const AirframeRecord& r) override { h.records_[index] = r; }  // (each relay its own file)
    void say(Level, const std::string& line) override { h.out_.lines.push_back("[" + name + "] " + line); }
  };
  struct RelayProcess {
    RelayIo ports;
    RelayStepper stepper;
    TickFollower ticks;
    RelayProcess(Harness& h, std::size_t k, const RelayStepperSettings& s, std::optional<AirframeRecord> record, const MissionRun& run)
        : ports(h, k), stepper(ports, s, std::move(record), run), ticks(h.follower()) {
      if (h.tick_) ticks.offer(tick_of(*h.tick_), h.t_s_);
    }
  };

  // The recorder's ports: what the trackers and the relay published, its rows out.
  struct RecorderIo final : RecorderPorts {
    explicit RecorderIo(Harness& harness) : h(harness) {}
    Harness& h;
    RecorderInput in;
    double now_s() override { return h.t_s_; }
    bool stop_requested() override { return h.signal_status_ != 0; }
    int stop_status() override { return h.signal_status_; }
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
        fly_tracker(i, tick_of(*tick_));
      }
      if (t.process && t.resume_at_s && t_s_ >= *t.resume_at_s) {  // SIGCONT: the ticks its reader holds, each flown in turn
        t.resume_at_s.reset();
        for (const auto& h : history_) t.process->ticks.offer(h, t_s_);
        for (FollowerNext n; (n = t.process->ticks.poll(t_s_, true)).event == FollowerEvent::kTick;) fly_tracker(i, n.tick);
      }
    }
    if (!relays_[0] && restart_at_s_ && t_s_ >= *restart_at_s_) {  // the launcher's restart: the airframe's record, the telemetry history
      restart_at_s_.reset();
      start_relay(0, records_.count(0) ? std::optional<AirframeRecord>(records_.at(0)) : std::nullopt);
      for (const auto& [id, s] : latest_) relays_[0]->ports.inbox.push_back(s);
      fly_relay(0);
    }
    for (auto it = late_plans_.begin(); it != late_plans_.end();) {  // a late plan arrives
      if (t_s_ < it->due_s) {
        ++it;
        continue;
      }
      if (relays_[it->to]) relays_[it->to]->ports.plans.push_back(it->plan);
      it = late_plans_.erase(it);
    }
    if (tick_) follow_ticks();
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
  // Every live process's tick source takes the ticks due (the clock alive).
  void follow_ticks() {
    const auto take = [this](TickFollower& f) {
      while (f.poll(t_s_, clock_alive_).event == FollowerEvent::kTick) {
      }
    };
    for (auto& t : trackers_) {
      if (t->process && !t->resume_at_s) take(t->process->ticks);
    }
    for (auto& r : relays_) {
      if (r) take(r->ticks);
    }
    take(recorder_ticks_);
    if (radio_) take(radio_ticks_);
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
  double t_s_ = 1000.0;  ///< the simulated wall clock
  std::vector<std::unique_ptr<TrackerIo>> trackers_;
  std::map<std::uint32_t, IncomingSample> latest_;
  RecorderIo recorder_io_;
  RecorderNode recorder_;
  ViewAssembler view_{viewer_settings()};
  bool in_recorder_ = false;
  int signal_status_ = 0;  ///< a signal (or ABORT: 4) stopped every process with this status
  TickFollower recorder_ticks_{follower()};
  TickFollower radio_ticks_{follower()};
  std::vector<std::unique_ptr<RelayProcess>> relays_;  ///< [k]: relay k + 1 (nullptr: its process is dead)
  std::vector<std::vector<RadioDecisionIn>> decisions_;  ///< [relay]: each relay's radio topic
  RadioIo radio_io_{*this};
  std::optional<radio::Radio> radio_model_;
  std::unique_ptr<RadioNode> radio_;
  std::map<std::size_t, AirframeRecord> records_;  ///< each relay's airframe record
  std::optional<double> restart_at_s_;
  std::optional<ConductorTick> tick_;
  std::vector<Tick> history_;  ///< the clock's last ticks
  bool clock_alive_ = true;     ///< false while the clock process is stopped
  struct DelayedPlan {
    double due_s;
    std::size_t to;
    PlanIn plan;
  };
  std::vector<DelayedPlan> late_plans_;
  std::optional<std::int64_t> last_tick_;
  std::vector<ConductorReport> reports_;
  Outcome out_;
};

// The mission of `steps` steps flown with `script`, and what the in-process engine records for it.
// The disk radio with this loss, delay per hop and seed (its range is the run's: Flown).
radio::RadioSettings disk_radio(double link_loss, int per_hop_delay_steps, std::uint64_t seed) {
  radio::RadioSettings disk;
  disk.kind = radio::RadioKind::kDisk;
  disk.link_loss = link_loss;
  disk.per_hop_delay_steps = per_hop_delay_steps;
  disk.seed = seed;
  return disk;
}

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

// A mission that ended early: its `n` rows (every step the clock announced, flown by
// everyone: complete) are the in-process run's, and the relay, the recorder and every
// tracker ended with `status`.
void check_rows_kept_and_ended(const Flown& f, std::size_t n, int status) {
  REQUIRE(f.out.rows.size() == n);
  check_in_process_prefix(f, n);
  CHECK(f.out.relay == status);
  CHECK(f.out.recorder == status);
  CHECK(f.out.trackers == std::vector<int>(f.truth.ids.size(), status));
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
  CHECK(f.out.trackers == std::vector<int>(f.truth.ids.size(), 0));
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
  // Everyone else waited for a first tick that never came: their start-up timeout, 4.
  std::vector<int> trackers(f.truth.ids.size(), 4);
  trackers[2] = -1;  // (never ran)
  CHECK(f.out.trackers == trackers);
  CHECK(f.out.relay == 4);
  CHECK(f.out.recorder == 4);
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
  CHECK(out.trackers == std::vector<int>(f.truth.ids.size(), 0));  // its successor joined at the newest tick: nothing skipped after its start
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
  script.radio = disk_radio(0.2, 2, 11);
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
  CHECK(out.trackers == std::vector<int>(f.truth.ids.size(), 4));  // the clock gone: their tick sources abort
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

TEST_CASE("mission harness: two relays under the disk radio (loss, a step per hop) record the in-process fleet trace byte for byte", "[mission][harness][fleet][radio]") {
  Script script;
  script.relays = 2;
  script.radio = disk_radio(0.3, 1, 5);
  const Flown f(40, script);
  CHECK(f.out.trace == f.expected);
  CHECK(f.out.view == f.expected);
  // Each relay heard what the radio brought it: some sample missed by each, and the two differ.
  long unheard_1 = 0, unheard_2 = 0, differ = 0;
  for (const auto& r : f.in_process) {
    for (std::size_t i = 0; i < r.relay_heard[0].size(); ++i) {
      unheard_1 += r.relay_heard[0][i] ? 0 : 1;
      unheard_2 += r.relay_heard[1][i] ? 0 : 1;
      differ += r.relay_heard[0][i] != r.relay_heard[1][i] ? 1 : 0;
    }
  }
  CHECK(unheard_1 > 0);
  CHECK(unheard_2 > 0);
  CHECK(differ > 0);
  CHECK(f.out.statuses() == std::vector<int>{0, 0, 0});  // clock, relay 1, recorder
  CHECK(f.out.peers == std::vector<int>{0});
  CHECK(f.out.radio == 0);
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
  CHECK(out.clock == 4);
  check_rows_kept_and_ended(f, 6, 4);
}

TEST_CASE("mission harness: the clock killed at step 7: every other process aborts (4) once it is gone for the follower's wait, the rows flown kept", "[mission][harness]") {
  Script script;
  script.clock_killed_at = 7;
  const Flown f(20, script);
  const auto& out = f.out;
  CHECK(out.clock == 137);
  check_rows_kept_and_ended(f, 7, 4);
}

TEST_CASE("mission harness: a tick the middleware refuses at step 5: the clock ends with 1, the others abort without it", "[mission][harness]") {
  Script script;
  script.tick_refused_at = 5;
  const Flown f(20, script);
  const auto& out = f.out;
  CHECK(out.conducted.end == ConductorResult::End::kTickRefused);
  CHECK(out.clock == 1);
  check_rows_kept_and_ended(f, 5, 4);
}

TEST_CASE("mission harness: SIGTERM to every process after step 6: each ends with 143, the rows flown kept", "[mission][harness]") {
  Script script;
  script.signal_at = 6;
  radio::RadioSettings disk;
  disk.kind = radio::RadioKind::kDisk;
  script.radio = disk;
  const Flown f(20, script);
  const auto& out = f.out;
  CHECK(out.conducted.end == ConductorResult::End::kSignalled);
  CHECK(out.clock == 143);
  CHECK(out.radio == 143);
  check_rows_kept_and_ended(f, 7, 143);
}

TEST_CASE("mission harness: two relays, relay 1 killed at step 6 for good: relay 2 flies on as the engine's does when relay 1 dies there", "[mission][harness][fleet]") {
  Script script;
  script.relays = 2;
  script.relay_killed_at = 6;
  script.relay_restarts_after_s = 1e9;  // never
  const Flown f(24, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 24);
  // The engine's run in which relay 1 dies at step 6: every column but the marks (the
  // engine knows the dead relay; the recorder misses its state).
  sim::RunSettings dies = f.rs;
  dies.fleet.dies_at_step = {{1, 6}};
  const auto engine = sim::run_online(f.truth, dies).rows;
  for (std::size_t k = 0; k < 24; ++k) {
    INFO("step " << k);
    sim::TraceRow got = out.rows[k];
    CHECK(got.missing == (k < 6 ? std::vector<std::string>{} : std::vector<std::string>{"relay1_state"}));
    got.missing.clear();
    CHECK(line_of(got) == line_of(engine[k]));
    CHECK(got.relay_alive == std::vector<bool>{k < 6, true});
  }
  CHECK(out.rows[23].relays[0].position_m == out.rows[6].relays[0].position_m);  // its airframe loiters where it was
  CHECK(out.rows[23].relays[0].speed_mps == 0.0);
  CHECK(out.said("[relay2] relay1 left (its plan writer is gone) at step 5: planning without it, its airframe loiters"));
  CHECK(out.said("[clock] relay1 silent for 6.0 s at step 6: going on without it"));
  CHECK(out.relay_processes == std::vector<int>{137});
  CHECK(out.peers == std::vector<int>{0});  // relay 1's writer gone: not a plan it missed
  CHECK(out.clock == 3);
  CHECK(out.recorder == 3);
}

TEST_CASE("mission harness: two relays, relay 1 killed at step 8 and restarted: it resumes from its airframe, the two plans of relay 2 it could not hear marked, then plans with it again", "[mission][harness][fleet]") {
  Script script;
  script.relays = 2;
  script.relay_killed_at = 8;
  script.relay_restarts_after_s = 1.0;
  const Flown f(20, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 20);
  check_in_process_prefix(f, 8);
  // Plans are VOLATILE: relay 2's plans of steps 7 and 8 went out before the successor
  // joined, so it plans steps 8 and 9 without them (marked); from step 10 with them.
  for (std::size_t k = 0; k < 20; ++k) {
    INFO("step " << k);
    CHECK(out.rows[k].missing == (k == 8 || k == 9 ? std::vector<std::string>{"relay2_plan"} : std::vector<std::string>{}));
  }
  CHECK(out.rows[8].relays[0].position_m == f.in_process[8].relays[0].position_m);  // resumed where the airframe is
  CHECK(out.rows[19].relay_alive == std::vector<bool>{true, true});
  CHECK(out.said("[relay1] resuming at step 8 from the airframe's record of step 7 (the step after the record)"));
  CHECK(out.said("[relay2] relay1 is back (its plan of step 8): planning with it again"));
  CHECK(out.said("[relay1] relay2 is back (its plan of step 9): planning with it again"));
  CHECK(out.relay_processes == std::vector<int>{137, 3});  // the successor planned two steps without relay 2's plan
  CHECK(out.peers == std::vector<int>{0});
  CHECK(out.statuses() == std::vector<int>{0, 3, 3});  // clock, relay 1's successor, recorder
}

TEST_CASE("mission harness: a tracker paused (SIGSTOP) past the clock's wait resumes, flies the ticks its reader kept, and exits 3 for the steps it skipped", "[mission][harness]") {
  const std::uint32_t id = test::short_scenario(1).ids[0];
  Script script;
  script.tracker_paused[id] = {4, 9.0};
  script.step_wall_s = 0.1;
  const Flown f(60, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 60);
  CHECK(out.rows[4].missing == std::vector<std::string>{fmt::format("relay_telemetry{}", id), fmt::format("truth{}", id)});
  CHECK(out.rows[59].missing.empty());  // flying again
  CHECK(out.conducted.ever_lost == std::vector<std::string>{fmt::format("tracker{}", id)});
  std::vector<int> trackers(f.truth.ids.size(), 0);
  trackers[0] = 3;  // it skipped the steps flown while it was stopped (README: a tracker that skipped steps)
  CHECK(out.trackers == trackers);
  CHECK(out.statuses() == std::vector<int>{3, 3, 3});  // clock, relay, recorder
}

TEST_CASE("mission harness: the radio's decision refused by the middleware at step 3: the radio ends with 1, the clock aborts without it", "[mission][harness]") {
  Script script;
  radio::RadioSettings disk;
  disk.kind = radio::RadioKind::kDisk;
  script.radio = disk;
  script.radio_refuses_at = 3;
  const Flown f(20, script);
  const auto& out = f.out;
  CHECK(out.radio == 1);
  CHECK(out.said("[clock] radio lost at step 3: the relay cannot know what it hears; aborting"));
  CHECK(out.clock == 4);
  CHECK(out.relay_processes == std::vector<int>{4});  // no decision for step 3: its radio wait, then it ends
  CHECK(out.recorder == 4);
  check_in_process_prefix(f, 3);
}

TEST_CASE("mission harness: with the radio, a relay that stays dead: the radio decides from its last state and says so (3), as do the clock and recorder", "[mission][harness]") {
  Script script;
  radio::RadioSettings disk;
  disk.kind = radio::RadioKind::kDisk;
  script.radio = disk;
  script.relay_killed_at = 5;
  script.relay_restarts_after_s = 1e9;
  const Flown f(12, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 12);
  check_in_process_prefix(f, 5);
  CHECK(out.radio == 3);
  CHECK(out.relay_processes == std::vector<int>{137});
  CHECK(out.clock == 3);
  CHECK(out.recorder == 3);
  CHECK(out.trackers == std::vector<int>(f.truth.ids.size(), 0));
}

TEST_CASE("mission harness: the clock paused (SIGSTOP) for 5 s, within the followers' wait: everyone waits, the in-process trace byte for byte, every role 0", "[mission][harness]") {
  Script script;
  script.clock_paused = Script::Pause{10, 5.0};
  const Flown f(20, script);
  CHECK(f.out.trace == f.expected);
  CHECK(f.out.statuses() == std::vector<int>{0, 0, 0});  // clock, relay, recorder
  CHECK(f.out.trackers == std::vector<int>(f.truth.ids.size(), 0));
}

TEST_CASE("mission harness: two relays, relay 2's plan of step 5 one second late (within the wait): nothing changes, the in-process trace", "[mission][harness][fleet]") {
  Script script;
  script.relays = 2;
  script.plan_late = Script::LatePlan{1, 5, 1.0};
  const Flown f(12, script);
  CHECK(f.out.trace == f.expected);
  CHECK(f.out.statuses() == std::vector<int>{0, 0, 0});
  CHECK(f.out.peers == std::vector<int>{0});
}

TEST_CASE("mission harness: two relays, relay 2's plan of step 5 three seconds late (past the wait): relay 1 plans step 6 without it, that row marked, relay 1 and the recorder 3", "[mission][harness][fleet]") {
  Script script;
  script.relays = 2;
  script.plan_late = Script::LatePlan{1, 5, 3.0};
  const Flown f(12, script);
  const auto& out = f.out;
  REQUIRE(out.rows.size() == 12);
  check_in_process_prefix(f, 6);
  for (std::size_t k = 0; k < 12; ++k) {
    INFO("step " << k);
    CHECK(out.rows[k].missing == (k == 6 ? std::vector<std::string>{"relay2_plan"} : std::vector<std::string>{}));
  }
  CHECK(out.said("[relay1] step 6: planned without the plan of relay 2 (late or silent)"));
  CHECK(out.statuses() == std::vector<int>{0, 3, 3});  // clock, relay 1, recorder
  CHECK(out.peers == std::vector<int>{0});
}
