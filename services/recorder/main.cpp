// uavrelay-recorder: writes the mission's trace and summary in the format of
// uavrelay-experiment (traces/<scenario>_<range_km>_<algorithm>_F<h>.csv and
// summary.csv), from the truth, relay state and estimate topics.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "../common/service.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/tools/cli.hpp"

using namespace uavrelay;
using namespace uavrelay::services;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Records a mission: summary.csv and a trace CSV, as uavrelay-experiment writes them.", "uavrelay-recorder"};
  MissionOptions mission;
  std::string out_dir;
  add_mission_options(app, mission);
  app.add_option("--out", out_dir, "output directory (default: the mission's out)");
  return tools::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission.file, mission.domain, argv[0]);
    if (!out_dir.empty()) m.config.out_dir = out_dir;
    setup_logging("recorder");
    install_signal_handlers();
    const auto& roster = m.trajectory.ids;
    const std::size_t N = roster.size();
    transport::Participant p(participant_settings(m, "recorder"));
    transport::WaitLoop loop;
    std::vector<transport::Reader<msg::SimTruthPubSubType>> truth;
    for (auto id : roster) {
      truth.push_back(p.reader<msg::SimTruthPubSubType>(transport::truth_topic(id), transport::kTelemetryQos));
      loop.attach(truth.back().condition());
    }
    auto state = p.reader<msg::RelayStatePubSubType>(transport::kRelayStateTopic, transport::kRelayStateQos);
    auto estimates = p.reader<msg::TrackerEstimatePubSubType>(transport::kRelayEstimatesTopic, transport::kRelayOutputQos);
    auto plans = p.reader<msg::RelayPlanPubSubType>(transport::kRelayPlanTopic, transport::kRelayOutputQos);
    loop.attach(state.condition());
    loop.attach(estimates.condition());
    StepReporter reporter(p, "recorder");
    TickSource ticks(p, reporter, loop);

    sim::SummaryRow row{m.config.scenario_id, m.config.range_m, m.config.algorithm, m.config.horizon, {}};
    fs::create_directories(fs::path(m.config.out_dir) / "traces");
    const fs::path trace_path = fs::path(m.config.out_dir) / "traces" / sim::trace_name(row);
    std::ofstream trace(trace_path);
    sim::write_trace_header(trace, N);
    sim::RunResult run;  // rows kept for the summary
    std::map<std::int64_t, std::vector<msg::SimTruth>> truth_by_step;
    std::map<std::int64_t, msg::RelayState> state_by_step;
    std::map<std::int64_t, std::vector<msg::TrackerEstimate>> est_by_step;
    std::optional<msg::RelayState> last_state;
    const bool lockstep = m.config.time == config::TimeMode::kLockstep;
    const double period_s = m.trajectory.step_s / m.config.time_scale;
    // Lockstep: the relay may itself wait one lease for a dead tracker before it
    // publishes, so the recorder waits two.
    const double wait_s = lockstep ? 2.0 * m.config.lease_s : std::min(m.config.lease_s, 0.5 * period_s);
    spdlog::info("domain {}, writing {}", m.config.domain_id, trace_path.string());
    std::int64_t step = -1;
    long fallbacks = 0;
    // Sources that stayed silent for a whole wait are not waited for again until
    // they publish (a dead relay or tracker must not stall every step).
    bool relay_lost = false;
    std::vector<bool> tracker_lost(N, false);
    const double silence_s = 4.0 * m.config.lease_s + 5.0;
    while (auto tick = ticks.next(step, silence_s)) {
      step = tick->step();
      const double deadline = wall_s() + wait_s;
      for (;;) {
        for (std::size_t i = 0; i < N; ++i) {
          std::vector<msg::SimTruth> got;
          truth[i].take(got);
          for (auto& g : got) {
            if (tracker_lost[i]) {
              tracker_lost[i] = false;
              spdlog::info("truth of tracker {} is back (step {})", roster[i], g.step());
            }
            truth_by_step[g.step()].push_back(g);
          }
        }
        std::vector<msg::RelayState> st;
        state.take(st);
        for (auto& x : st) {
          if (relay_lost) {
            relay_lost = false;
            spdlog::info("relay is back (step {})", x.step());
          }
          state_by_step[x.step()] = x;
        }
        std::vector<msg::TrackerEstimate> es;
        estimates.take(es);
        for (auto& e : es) est_by_step[e.step()].push_back(e);
        std::vector<msg::RelayPlan> pl;
        plans.take(pl);
        for (auto& x : pl) run.plan_ms.push_back(x.compute_ms());
        const bool have_state = state_by_step.count(step) > 0;
        const bool have_est = have_state && est_by_step[step].size() >= state_by_step[step].estimate_count();
        bool have_truth = true;
        for (std::size_t i = 0; i < N; ++i) {
          const auto& ts = truth_by_step[step];
          const bool got = std::any_of(ts.begin(), ts.end(), [&](const auto& t) { return t.uav_id() == roster[i]; });
          have_truth = have_truth && (got || tracker_lost[i]);
        }
        if (((have_state && have_est) || relay_lost) && have_truth) break;
        if (stop_requested().load()) break;
        if (wall_s() > deadline) {
          if (!have_state && !relay_lost) {
            relay_lost = true;
            spdlog::warn("relay silent for {:.3f} s at step {}: holding its last state", wait_s, step);
          }
          for (std::size_t i = 0; i < N; ++i) {
            const auto& ts = truth_by_step[step];
            const bool got = std::any_of(ts.begin(), ts.end(), [&](const auto& t) { return t.uav_id() == roster[i]; });
            if (!got && !tracker_lost[i]) {
              tracker_lost[i] = true;
              spdlog::warn("truth of tracker {} silent at step {}: using the mission's trajectory", roster[i], step);
            }
          }
          break;
        }
        loop.wait(std::chrono::milliseconds(5));
      }
      if (stop_requested().load()) break;
      sim::TraceRow r;
      r.step = static_cast<int>(step);
      r.t_s = tick->t_s();
      if (auto it = state_by_step.find(step); it != state_by_step.end()) last_state = it->second;
      if (last_state) {
        r.relay = {mobility::Vec2(last_state->position_m()[0], last_state->position_m()[1]), last_state->heading_rad(),
                   last_state->speed_mps()};
      }
      bool fell_back = !state_by_step.count(step);
      r.truth_m = m.trajectory.positions_at(static_cast<std::size_t>(step));  // the mission's truth ...
      std::vector<bool> heard(N, false);
      for (const auto& t : truth_by_step[step]) {  // ... which the trackers' truth topics must equal
        const auto it = std::find(roster.begin(), roster.end(), t.uav_id());
        if (it == roster.end()) continue;
        const auto i = static_cast<std::size_t>(it - roster.begin());
        r.truth_m[i] = mobility::Vec2(t.position_m()[0], t.position_m()[1]);
        heard[i] = true;
      }
      fell_back = fell_back || std::count(heard.begin(), heard.end(), false) > 0;
      r.estimate_m.assign(N, mobility::Vec2::Constant(std::numeric_limits<double>::quiet_NaN()));
      for (const auto& e : est_by_step[step]) {
        const auto it = std::find(roster.begin(), roster.end(), e.uav_id());
        if (it != roster.end()) r.estimate_m[static_cast<std::size_t>(it - roster.begin())] = mobility::Vec2(e.position_m()[0], e.position_m()[1]);
      }
      r.score = sim::score_step(r.relay.position_m, r.truth_m, m.config.range_m);
      if (fell_back && (++fallbacks <= 5 || fallbacks % 100 == 0)) {
        spdlog::warn("step {}: incomplete data (relay state {}, truth {}/{}); using the last relay state and the mission's truth",
                     step, state_by_step.count(step) ? "ok" : "missing", std::count(heard.begin(), heard.end(), true), N);
      }
      sim::write_trace_row(trace, r);
      run.rows.push_back(std::move(r));
      // Drop this step and anything older that arrived late (bounded memory).
      truth_by_step.erase(truth_by_step.begin(), truth_by_step.upper_bound(step));
      state_by_step.erase(state_by_step.begin(), state_by_step.upper_bound(step));
      est_by_step.erase(est_by_step.begin(), est_by_step.upper_bound(step));
      reporter.done(step);
      if (tick->last()) break;
    }
    trace.flush();
    row.totals = sim::summarize(run);
    {
      std::ofstream f(fs::path(m.config.out_dir) / "summary.csv");
      f << sim::kSummaryHeader << "\n" << sim::summary_line(row) << "\n";
    }
    const auto& t = row.totals;
    const auto minutes = [&](long steps) { return static_cast<double>(steps) * m.trajectory.step_s / 60.0; };
    spdlog::info("{} steps recorded ({} incomplete): connected {:.1f} min ({:.1f} %), feasible {:.1f} min, star {:.1f} min",
                 t.steps, fallbacks, minutes(t.graph_connected_steps),
                 t.steps > 0 ? 100.0 * static_cast<double>(t.graph_connected_steps) / static_cast<double>(t.steps) : 0.0,
                 minutes(t.graph_feasible_steps), minutes(t.star_connected_steps));
    p.flush(std::chrono::milliseconds(2000));  // deliver the last samples before leaving
    return tools::kExitOk;
  });
}
