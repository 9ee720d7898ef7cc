// uavrelay-relay: the relay UAV. On every clock tick it fuses the trackers'
// telemetry (rejecting and counting bad samples), plans with the library planner,
// publishes its estimates, state and plan, and reports the step done. In
// simulation it flies its own plan.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "../common/service.hpp"
#include "uavrelay/sim/nodes.hpp"
#include "uavrelay/tools/cli.hpp"

using namespace uavrelay;
using namespace uavrelay::services;
namespace fs = std::filesystem;

namespace {

// Which field made a sample non-finite or implausible (for the log).
std::string describe(const estimation::TelemetrySample& s, estimation::SampleVerdict v,
                     const estimation::FilterBankSettings& limits) {
  const auto bad3 = [](const char* name, const estimation::Vec3& x, const std::function<bool(double)>& bad) {
    for (int i = 0; i < 3; ++i) {
      if (bad(x[i])) return fmt::format("{}[{}] = {}", name, i, x[i]);
    }
    return std::string();
  };
  using estimation::SampleVerdict;
  if (v == SampleVerdict::kRejectedNonFinite) {
    if (!std::isfinite(s.stamp_s)) return "t_s is not finite";
    const auto nf = [](double x) { return !std::isfinite(x); };
    for (auto [name, vec] : {std::pair{"position_m", s.position_m}, {"velocity_mps", s.velocity_mps}, {"accel_mps2", s.accel_mps2}}) {
      if (auto d = bad3(name, vec, nf); !d.empty()) return d + " is not finite";
    }
  }
  if (v == SampleVerdict::kRejectedImplausible) {
    if (s.velocity_mps.norm() > limits.max_speed_mps) return fmt::format("|velocity_mps| = {:.1f} > {}", s.velocity_mps.norm(), limits.max_speed_mps);
    if (s.accel_mps2.norm() > limits.max_accel_mps2) return fmt::format("|accel_mps2| = {:.1f} > {}", s.accel_mps2.norm(), limits.max_accel_mps2);
    return "position_m beyond the plausibility limit";
  }
  return std::string(estimation::to_string(v));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The relay UAV of a mission: filter bank + planner; rt/relay/{state,plan,estimates}.", "uavrelay-relay"};
  MissionOptions mission;
  std::string out_dir;
  add_mission_options(app, mission);
  app.add_option("--out", out_dir, "where relay_samples.csv goes (default: the mission's out)");
  return tools::run_cli(app, argc, argv, [&] {
    Mission m = load_mission(mission.file, mission.domain, argv[0]);
    if (!out_dir.empty()) m.config.out_dir = out_dir;
    setup_logging("relay");
    install_signal_handlers();
    const auto& sc = m.config.scenario;
    const sim::RelaySettings rs = config::relay_settings(sc, *sim::parse_algorithm(m.config.algorithm), m.config.horizon,
                                                         m.config.range_m, m.trajectory.step_s);
    const auto& roster = m.trajectory.ids;
    sim::RelayNode node(rs, roster);

    transport::Participant p(participant_settings(m, "relay"));
    std::map<std::uint32_t, transport::Reader<msg::TrackerTelemetryPubSubType>> telemetry;
    transport::WaitLoop loop;
    for (auto id : roster) {
      auto [it, ok] = telemetry.emplace(id, p.reader<msg::TrackerTelemetryPubSubType>(transport::telemetry_topic(id),
                                                                                      transport::kTelemetryQos));
      loop.attach(it->second.condition());
    }
    auto state_writer = p.writer<msg::RelayStatePubSubType>(transport::kRelayStateTopic, transport::kRelayStateQos);
    auto plan_writer = p.writer<msg::RelayPlanPubSubType>(transport::kRelayPlanTopic, transport::kRelayOutputQos);
    auto est_writer = p.writer<msg::TrackerEstimatePubSubType>(transport::kRelayEstimatesTopic, transport::kRelayOutputQos);
    StepReporter reporter(p, "relay");
    TickSource ticks(p, reporter, loop);

    // The simulated airframe: its kinematic state outlives the relay process (as a
    // real airframe outlives its companion computer's software), so a restarted relay
    // resumes from where the airframe is instead of starting over at the centroid.
    const fs::path airframe = fs::path(m.config.out_dir) / "relay_airframe.state";
    fs::create_directories(m.config.out_dir);
    int resumed_logs = 0;
    if (std::ifstream in(airframe); in) {
      std::int64_t saved_step = -1;
      double x = 0, y = 0, heading = 0, speed = 0;
      if (in >> saved_step >> x >> y >> heading >> speed) {
        node.resume({mobility::Vec2(x, y), heading, speed});
        resumed_logs = 3;
        spdlog::warn("resuming from the airframe's last state (step {}: x {:.3f} m, y {:.3f} m, heading {:.4f} rad)",
                     saved_step, x, y, heading);
      }
    }
    const auto save_airframe = [&](std::int64_t next_step, const mobility::RelayState& s) {
      const fs::path tmp = airframe.string() + ".part";
      {
        std::ofstream out(tmp);
        out << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g}\n", next_step, s.position_m.x(), s.position_m.y(),
                           s.heading_rad, s.speed_mps);
      }
      fs::rename(tmp, airframe);
    };
    spdlog::info("domain {}, {} F={} R={:g} km, {} trackers; waiting for the clock", m.config.domain_id,
                 m.config.algorithm, m.config.horizon, m.config.range_m / 1000.0, roster.size());

    std::map<std::uint32_t, std::vector<msg::TrackerTelemetry>> pending;
    std::map<std::uint32_t, std::int64_t> newest;  // newest step received per tracker
    std::map<std::uint32_t, bool> lost;
    std::map<std::uint32_t, long> rejections_logged;
    for (auto id : roster) {
      newest[id] = -1;
      lost[id] = false;
    }
    const bool lockstep = m.config.time == config::TimeMode::kLockstep;
    const double period_s = m.trajectory.step_s / m.config.time_scale;
    const double wait_s = lockstep ? m.config.lease_s : std::min(m.config.lease_s, 0.25 * period_s);
    std::int64_t step = -1;
    const double silence_s = 4.0 * m.config.lease_s + 5.0;
    while (auto tick = ticks.next(step, silence_s)) {
      step = tick->step();
      const double t = tick->t_s();
      const double deadline = wall_s() + wait_s;
      for (;;) {  // gather telemetry of this step from every tracker not known lost
        for (auto& [id, reader] : telemetry) {
          std::vector<msg::TrackerTelemetry> got;
          reader.take(got);
          for (auto& g : got) {
            if (g.uav_id() == id) newest[id] = std::max(newest[id], g.step());
            if (lost[id] && g.uav_id() == id) {
              lost[id] = false;
              spdlog::info("tracker {} is back (step {}): fusing it again", id, g.step());
            }
            pending[id].push_back(std::move(g));
          }
          if (!lost[id] && newest[id] >= 0 && reader.alive_writers() == 0 && reader.matched() == 0 && newest[id] < step) {
            lost[id] = true;
            spdlog::warn("tracker {} left (liveliness lost): predicting it from its filter", id);
          }
        }
        bool all = true;
        for (auto id : roster) all = all && (lost[id] || newest[id] >= step);
        if (all || stop_requested().load()) break;
        if (wall_s() > deadline) {
          for (auto id : roster) {
            if (!lost[id] && newest[id] < step) {
              lost[id] = true;
              spdlog::warn("tracker {} silent for {:.3f} s at step {}: predicting it from its filter", id, wait_s, step);
            }
          }
          break;
        }
        loop.wait(std::chrono::milliseconds(5));
      }
      if (stop_requested().load()) break;
      // Fuse in roster order, each tracker's samples in step order: the order of the in-process engine.
      for (auto id : roster) {
        auto& q = pending[id];
        std::stable_sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.step() < b.step(); });
        std::vector<msg::TrackerTelemetry> later;
        for (auto& sample : q) {
          if (sample.step() > step && sample.uav_id() == id) {
            later.push_back(sample);
            continue;
          }
          estimation::TelemetrySample s = to_sample(sample);
          estimation::SampleVerdict v;
          if (sample.uav_id() != id) {
            v = estimation::SampleVerdict::kRejectedUnknownId;  // a sample on another UAV's topic
            s.id = 0;
            (void)node.ingest(s);  // counted by the bank as unknown
          } else {
            v = node.ingest(s);
          }
          if (!estimation::accepted(v)) {
            const long n = ++rejections_logged[id];
            if (n <= 10 || n % 100 == 0) {
              spdlog::warn("rejected sample #{} on {} (uav_id {}, step {}): {}", n, transport::telemetry_topic(id),
                           sample.uav_id(), sample.step(), describe(s, v, node.bank().settings()));
            }
          }
        }
        q = std::move(later);
      }
      const double t0 = wall_s();
      const sim::RelayStep rstep = node.step(t);
      const double compute_ms = 1000.0 * (wall_s() - t0);
      // Estimates first, then the state that counts them, then the plan.
      std::uint32_t count = 0;
      for (std::size_t j = 0; j < rstep.ids.size(); ++j) {
        const auto id = rstep.ids[j];
        const estimation::Estimate* e = &rstep.estimates[j];
        msg::TrackerEstimate est;
        transport::to_stamp(t, est.stamp());
        est.t_s(t);
        est.step(step);
        est.uav_id(id);
        est.position_m({e->position_m().x(), e->position_m().y(), e->position_m().z()});
        est.velocity_mps({e->velocity_mps().x(), e->velocity_mps().y(), e->velocity_mps().z()});
        std::array<double, 36> cov{};
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c) cov[static_cast<std::size_t>(6 * r + c)] = e->P(r, c);
        est.covariance(cov);
        est.stale(lost[id]);
        const auto counters = node.bank().counters(id);
        est.samples_fused(static_cast<std::uint32_t>(counters.accepted_count()));
        est.samples_rejected(static_cast<std::uint32_t>(counters.rejected()));
        est_writer.write(est);
        ++count;
      }
      msg::RelayState st;
      transport::to_stamp(t, st.stamp());
      st.t_s(t);
      st.step(step);
      st.position_m({rstep.state.position_m.x(), rstep.state.position_m.y(), sc.sensors.altitude_m});
      st.heading_rad(rstep.state.heading_rad);
      st.speed_mps(rstep.state.speed_mps);
      st.estimate_count(count);
      state_writer.write(st);
      msg::RelayPlan plan;
      transport::to_stamp(t, plan.stamp());
      plan.t_s(t);
      plan.step(step);
      plan.algorithm(m.config.algorithm);
      plan.compute_ms(compute_ms);
      if (rstep.plan) {
        plan.mode(rstep.single_hop_mode ? msg::RelayPlan_Constants::MODE_SINGLE_HOP : msg::RelayPlan_Constants::MODE_MULTI_HOP);
        plan.status(rstep.plan->status == planning::PlanStatus::kExactSolution ? msg::RelayPlan_Constants::STATUS_EXACT
                                                                               : msg::RelayPlan_Constants::STATUS_GREEDY_HEURISTIC);
        plan.objective_value(rstep.plan->objective_value);
        plan.predicted_connectivity(rstep.plan->predicted_connectivity);
        for (const auto& w : rstep.plan->waypoints) {
          plan.waypoints_x_m().push_back(w.position_m.x());
          plan.waypoints_y_m().push_back(w.position_m.y());
          plan.waypoints_heading_rad().push_back(w.heading_rad);
          plan.waypoints_speed_mps().push_back(w.speed_mps);
        }
      } else {
        plan.mode(msg::RelayPlan_Constants::MODE_BASELINE);
        plan.status(msg::RelayPlan_Constants::STATUS_NO_PLAN);
      }
      plan_writer.write(plan);
      save_airframe(step + 1, rstep.next);
      if (resumed_logs > 0) {  // after a restart, say where the first steps were flown from
        --resumed_logs;
        spdlog::info("step {}: at x {:.3f} m, y {:.3f} m", step, rstep.state.position_m.x(), rstep.state.position_m.y());
      }
      reporter.done(step);
      if (tick->last()) break;
    }
    // Sample verdicts, per tracker: in the log and next to the recorder's outputs.
    if (!stop_requested().load() && step >= 0) fs::remove(airframe);  // mission complete: the next one starts fresh
    std::ofstream f(fs::path(m.config.out_dir) / "relay_samples.csv");
    f << "uav_id,verdict,count\n";
    std::vector<std::uint32_t> ids(roster.begin(), roster.end());
    ids.push_back(0);  // samples on a topic that did not match their uav_id
    for (auto id : ids) {
      const auto c = node.bank().counters(id);
      for (std::size_t v = 0; v < estimation::kSampleVerdictCount; ++v) {
        const auto verdict = static_cast<estimation::SampleVerdict>(v);
        if (c.count(verdict) > 0) f << id << "," << estimation::to_string(verdict) << "," << c.count(verdict) << "\n";
      }
    }
    spdlog::info("{} at step {}; samples fused {}, rejected {}", stop_requested().load() ? "stopped by signal" : "done",
                 step, node.bank().counters().accepted_count(), node.bank().counters().rejected());
    p.flush(std::chrono::milliseconds(2000));  // deliver the last samples before leaving
    return tools::kExitOk;
  });
}
