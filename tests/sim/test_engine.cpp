// The in-process engine: determinism, scoring, the baseline, control-set compliance,
// the relay node's handling of partial and bad telemetry, the paper preset.
#include <catch2/catch.hpp>
#include <cmath>

#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/network/bounds.hpp"
#include "uavrelay/planning/objectives.hpp"
#include "uavrelay/sim/run.hpp"

using namespace uavrelay;
using namespace uavrelay::sim;

namespace {
mobility::Trajectory short_scenario(int index, int steps) {
  auto spec = mobility::published_scenario(index);
  spec.steps = steps;
  return mobility::generate_trajectory(spec);
}

RunSettings settings_for(Algorithm a, int horizon, double range_m, std::uint64_t seed = 3) {
  RunSettings s;
  s.relay.algorithm = a;
  s.relay.horizon_steps = horizon;
  s.relay.range_m = range_m;
  s.seed = seed;
  return s;
}

bool same_rows(const RunResult& a, const RunResult& b) {
  if (a.rows.size() != b.rows.size()) return false;
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    const auto &x = a.rows[k], &y = b.rows[k];
    if (x.relay.position_m != y.relay.position_m || x.relay.heading_rad != y.relay.heading_rad ||
        x.relay.speed_mps != y.relay.speed_mps || x.truth_m != y.truth_m || x.estimate_m != y.estimate_m ||
        x.score.graph_connected != y.score.graph_connected || x.score.star_connected != y.score.star_connected) {
      return false;
    }
  }
  return true;
}

// Independent scoring: brute-force distances and a BFS over the disk graph.
bool bfs_connected(const std::vector<Vec2>& nodes, double r) {
  std::uint64_t seen = 1, todo = 1;  // bit masks, node 0 first (fewer than 64 nodes)
  while (todo != 0) {
    const auto a = static_cast<std::size_t>(__builtin_ctzll(todo));
    todo &= todo - 1;
    for (std::size_t b = 0; b < nodes.size(); ++b) {
      const std::uint64_t bit = std::uint64_t{1} << b;
      if ((seen & bit) == 0 && (nodes[a] - nodes[b]).squaredNorm() <= r * r) {
        seen |= bit;
        todo |= bit;
      }
    }
  }
  return seen == (std::uint64_t{1} << nodes.size()) - 1;
}
}  // namespace

TEST_CASE("same seed gives identical runs, another seed other noise", "[sim][determinism]") {
  const auto truth = short_scenario(4, 200);
  for (Algorithm a : {Algorithm::kHybrid, Algorithm::kBridge, Algorithm::kCenterOfMass}) {
    const auto r1 = run_online(truth, settings_for(a, 2, 1500.0));
    const auto r2 = run_online(truth, settings_for(a, 2, 1500.0));
    REQUIRE(same_rows(r1, r2));
    const auto r3 = run_online(truth, settings_for(a, 2, 1500.0, 4));
    REQUIRE(r3.rows[10].estimate_m != r1.rows[10].estimate_m);
  }
}

TEST_CASE("step scores equal an independent recomputation and never exceed the bound", "[sim][scoring]") {
  const auto truth = short_scenario(12, 600);
  for (Algorithm a : {Algorithm::kSingleHop, Algorithm::kMidpoint, Algorithm::kBridge}) {
    const auto run = run_online(truth, settings_for(a, 1, 2000.0));
    for (std::size_t k = 0; k < run.rows.size(); ++k) {
      const auto& row = run.rows[k];
      REQUIRE(row.truth_m == truth.positions_at(k));  // scored on truth
      bool star = true;
      for (const Vec2& p : row.truth_m) star = star && (p - row.relay.position_m).norm() <= 2000.0;
      std::vector<Vec2> all{row.relay.position_m};
      all.insert(all.end(), row.truth_m.begin(), row.truth_m.end());
      REQUIRE(row.score.star_connected == star);
      REQUIRE(row.score.graph_connected == bfs_connected(all, 2000.0));
      REQUIRE((!row.score.graph_connected || row.score.graph_feasible));
      REQUIRE((!row.score.star_connected || row.score.star_feasible));
      REQUIRE(row.score.graph_feasible == (row.score.graph_connected || network::multi_hop_feasible(row.truth_m, 2000.0)));
    }
    const auto s = summarize(run);
    REQUIRE(s.steps == 600);
    REQUIRE(s.graph_connected_steps <= s.graph_feasible_steps);
    REQUIRE(s.graph_feasible_steps > 0);
    REQUIRE(s.graph_feasible_steps < 600);  // the run reaches the end of the feasible window
  }
}

TEST_CASE("the baseline sits at the centroid of the estimates", "[sim][baseline]") {
  const auto truth = short_scenario(2, 300);
  const auto run = run_online(truth, settings_for(Algorithm::kCenterOfMass, 1, 50000.0));
  for (const auto& row : run.rows) {
    REQUIRE(row.relay.position_m == planning::center_of_mass(row.estimate_m));
    // Estimates are the filters' (not the truth), within a few sigma of it.
    for (std::size_t i = 0; i < row.truth_m.size(); ++i) REQUIRE((row.estimate_m[i] - row.truth_m[i]).norm() < 20.0);
  }
  REQUIRE(run.rows[5].estimate_m[0] != run.rows[5].truth_m[0]);
}

TEST_CASE("every relay move respects the control set and the turn limit", "[sim][kinematics]") {
  const auto truth = short_scenario(7, 400);
  for (Algorithm a : {Algorithm::kSingleHop, Algorithm::kNearestPoint, Algorithm::kHybrid, Algorithm::kBridge}) {
    const auto s = settings_for(a, 2, 3000.0);
    const auto run = run_online(truth, s);
    const auto controls = s.relay.controls.controls();
    for (std::size_t k = 1; k < run.rows.size(); ++k) {
      const auto& prev = run.rows[k - 1].relay;
      const auto& now = run.rows[k].relay;
      bool matched = false;
      for (const auto& u : controls) {
        const auto x = mobility::step_relay(prev, u, truth.step_s);
        matched = matched || (x.position_m == now.position_m && x.heading_rad == now.heading_rad);
      }
      INFO(to_string(a) << " step " << k);
      REQUIRE(matched);
      REQUIRE(std::abs(mobility::wrap_angle(now.heading_rad - prev.heading_rad)) <= s.relay.controls.max_turn_rad() + 1e-12);
    }
    REQUIRE(run.rows[0].relay.heading_rad == s.relay.start_heading_rad);
  }
}

TEST_CASE("tracker nodes draw their own seeded noise stream", "[sim][determinism]") {
  mobility::TrackerState truth;
  truth.position_m = Vec2(10, 20);
  SensorSettings sensors;
  TrackerNode a(2, sensors, 99), b(2, sensors, 99), c(3, sensors, 99);
  Rng reference(derive_seed(99, 2));
  for (int k = 0; k < 5; ++k) {
    const auto sa = a.sense(truth, k * 2.0);
    const auto want = sense(truth, 2, k * 2.0, sensors, reference);
    REQUIRE(sa.position_m == want.position_m);
    REQUIRE(sa.accel_mps2 == want.accel_mps2);
    REQUIRE(b.sense(truth, k * 2.0).position_m == sa.position_m);
    REQUIRE(c.sense(truth, k * 2.0).position_m != sa.position_m);
  }
}

TEST_CASE("the relay plans on the trackers it has and rejects strangers", "[sim][relay]") {
  RelaySettings rs;
  rs.algorithm = Algorithm::kMidpoint;
  rs.horizon_steps = 2;
  rs.range_m = 5000.0;
  RelayNode relay(rs, {1, 2, 3});
  // Nothing yet: the relay waits and plans nothing.
  const auto idle = relay.step(0.0);
  REQUIRE_FALSE(idle.plan.has_value());
  REQUIRE(idle.ids.empty());
  estimation::TelemetrySample s;
  s.id = 1;
  s.stamp_s = 2.0;
  s.position_m = estimation::Vec3(100, 0, 0);
  s.velocity_mps = estimation::Vec3(30, 0, 0);
  REQUIRE(relay.ingest(s) == estimation::SampleVerdict::kInitialized);
  s.id = 3;
  s.position_m = estimation::Vec3(-900, 400, 0);
  REQUIRE(relay.ingest(s) == estimation::SampleVerdict::kInitialized);
  s.id = 9;
  REQUIRE(relay.ingest(s) == estimation::SampleVerdict::kRejectedUnknownId);
  s.id = 1;
  s.position_m.x() = std::nan("");
  REQUIRE(relay.ingest(s) == estimation::SampleVerdict::kRejectedNonFinite);
  const auto st = relay.step(2.0);
  REQUIRE(st.ids == std::vector<mobility::UavId>{1, 3});
  REQUIRE(st.plan.has_value());
  REQUIRE(st.plan->waypoints.size() == 2);
  REQUIRE(st.state.position_m.isApprox(Vec2(-400, 200)));  // starts at the centroid
  REQUIRE(st.next.position_m == st.plan->waypoints.front().position_m);
  REQUIRE(relay.step(4.0).state.position_m == st.next.position_m);
}

TEST_CASE("hybrid reports which plan it flew", "[sim][hybrid]") {
  const auto truth = short_scenario(1, 2500);
  const auto s = settings_for(Algorithm::kHybrid, 1, 50000.0);
  RelayNode relay(s.relay, truth.ids);
  std::vector<TrackerNode> trackers;
  for (auto id : truth.ids) trackers.emplace_back(id, s.sensors, s.seed);
  int single = 0, multi = 0;
  for (std::size_t k = 0; k < truth.steps(); k += 1) {
    const double t = static_cast<double>(k) * 2.0;
    for (std::size_t i = 0; i < trackers.size(); ++i) (void)relay.ingest(trackers[i].sense(truth.states[k][i], t));
    const auto st = relay.step(static_cast<double>(k) * 2.0);
    (st.single_hop_mode ? single : multi)++;
    if (!st.single_hop_mode) {
      // Midpoint mode only when no single-hop sequence has a positive probability.
      planning::SingleHopObjective sh;
      planning::HorizonPrediction p;
      p.centers_m.emplace_back();
      p.radii_m.emplace_back();
      for (const auto id : st.ids) {
        const auto e = relay.bank().estimate_at(id, t + 2.0);
        p.centers_m[0].emplace_back(e->position_m().head<2>());
        p.radii_m[0].push_back(10.0 * e->velocity_mps().head<2>().norm());
      }
      planning::PlannerSettings ps;
      ps.range_m = 50000.0;
      REQUIRE(planning::plan(st.state, sh, p, ps).stage_values.front() == 0.0);
    }
  }
  REQUIRE(single > 0);
  REQUIRE(multi > 0);
}

TEST_CASE("paper preset: averaged estimates, scoring on them, F-step blocks", "[sim][paper]") {
  const auto truth = short_scenario(3, 120);
  SensorSettings sensors;
  estimation::KalmanModel filter;
  const auto one = averaged_estimates(truth, sensors, filter, 1, 5);
  const auto many = averaged_estimates(truth, sensors, filter, 64, 5);
  double err_one = 0.0, err_many = 0.0;
  for (std::size_t k = 20; k < truth.steps(); ++k) {
    for (std::size_t i = 0; i < truth.trackers(); ++i) {
      err_one += (one.position_m[k][i] - truth.states[k][i].position_m).squaredNorm();
      err_many += (many.position_m[k][i] - truth.states[k][i].position_m).squaredNorm();
    }
  }
  REQUIRE(err_many < err_one / 8.0);  // averaging 64 runs shrinks the variance ~64x
  RelaySettings rs;
  rs.algorithm = Algorithm::kMidpoint;
  rs.horizon_steps = 4;
  rs.range_m = 1200.0;
  const auto run = run_paper(truth, many, rs);
  REQUIRE(run.rows.size() == truth.steps());
  for (const auto& row : run.rows) {
    REQUIRE(row.estimate_m == many.position_m[static_cast<std::size_t>(row.step)]);
    const auto want = score_step(row.relay.position_m, row.estimate_m, 1200.0);
    REQUIRE(row.score.graph_connected == want.graph_connected);
    REQUIRE(row.score.star_feasible == want.star_feasible);
  }
  // The baseline of the preset is the centroid of the averaged estimates.
  rs.algorithm = Algorithm::kCenterOfMass;
  const auto com = run_paper(truth, many, rs);
  for (const auto& row : com.rows) REQUIRE(row.relay.position_m == planning::center_of_mass(row.estimate_m));
}

TEST_CASE("summaries count flags and take the median and maximum of the relay step times", "[sim][summary]") {
  RunResult run;
  for (int k = 0; k < 4; ++k) {
    TraceRow r;
    r.step = k;
    r.score.graph_connected = k < 3;
    r.score.graph_feasible = true;
    r.score.star_connected = k == 0;
    run.rows.push_back(r);
  }
  run.plan_ms = {1.0, 4.0, 2.0, 3.0};
  auto s = summarize(run);
  REQUIRE(s.steps == 4);
  REQUIRE(s.graph_connected_steps == 3);
  REQUIRE(s.graph_feasible_steps == 4);
  REQUIRE(s.star_connected_steps == 1);
  REQUIRE(s.star_feasible_steps == 0);
  REQUIRE(s.plan_ms_median == 2.5);
  REQUIRE(s.plan_ms_max == 4.0);
  run.plan_ms = {5.0, 1.0, 9.0};
  s = summarize(run);
  REQUIRE(s.plan_ms_median == 5.0);
  REQUIRE(s.plan_ms_max == 9.0);
}

TEST_CASE("the innovation gate refuses no genuine sample of the published scenarios (both noise presets)",
          "[sim][gate]") {
  // Every sample the online model fuses in the paper's grid: 20 scenarios x 3 trackers
  // x 5120 steps, with the paper-text sensors and with the authors' (true noise 10x
  // below what their filter assumes). Not one may be gated, or docs/results.md would
  // no longer be what the code computes.
  struct Preset {
    estimation::NoiseSettings sensor, filter;
  };
  for (const Preset p : {Preset{estimation::NoiseSettings{}, estimation::NoiseSettings{}},
                         Preset{kAuthorsSensorNoise, kAuthorsFilterNoise}}) {
    long fused = 0, refused = 0;
    std::string first_refused;  // one REQUIRE per scenario, not per sample: 614 400 of them are slow under ASan
    for (int index = 1; index <= 20; ++index) {
      const auto truth = mobility::generate_trajectory(mobility::published_scenario(index));
      estimation::FilterBankSettings fs;
      fs.model.noise = p.filter;
      estimation::FilterBank bank(fs);
      SensorSettings sensors;
      sensors.noise = p.sensor;
      std::vector<TrackerNode> nodes;
      for (auto id : truth.ids) nodes.emplace_back(id, sensors, scenario_seed(1, static_cast<std::size_t>(index - 1)));
      for (std::size_t k = 0; k < truth.steps(); ++k) {
        for (std::size_t i = 0; i < nodes.size(); ++i) {
          const auto v = bank.ingest(nodes[i].sense(truth.states[k][i], static_cast<double>(k) * truth.step_s));
          if (estimation::accepted(v)) {
            ++fused;
          } else if (refused++ == 0) {
            first_refused = "scenario " + std::to_string(index) + ", step " + std::to_string(k) + ", tracker " +
                            std::to_string(i);
          }
        }
      }
      INFO("first refused: " << first_refused);
      REQUIRE(refused == 0);
      REQUIRE(bank.counters().count(estimation::SampleVerdict::kRejectedInnovation) == 0);
    }
    REQUIRE(fused == 20L * 3 * 5120);
  }
}

TEST_CASE("radio in process: a radio that delivers everything is the ideal run, one that delivers nothing leaves only step 0",
          "[sim][radio]") {
  const auto truth = short_scenario(1, 300);
  const RunSettings ideal = settings_for(Algorithm::kHybrid, 2, 100000.0);
  const auto reference = run_online(truth, ideal);
  // The disk radio with R far beyond the scenario: every link, every step, no delay.
  RunSettings everywhere = ideal;
  everywhere.radio.kind = radio::RadioKind::kDisk;
  everywhere.radio.range_m = 1.0e9;
  const auto all = run_online(truth, everywhere);
  REQUIRE(same_rows(reference, all));
  for (const auto& row : all.rows) {
    for (std::size_t i = 0; i < truth.trackers(); ++i) {
      REQUIRE(row.heard[i]);
      REQUIRE(row.sample_age_s[i] == 0.0);
    }
  }
  // R = 1 m: after step 0 (the relay starts among the trackers: all arrive) nothing
  // does; the relay flies on its filters' predictions and its newest samples age.
  RunSettings nowhere = ideal;
  nowhere.radio.kind = radio::RadioKind::kDisk;
  nowhere.radio.range_m = 1.0;
  const auto none = run_online(truth, nowhere);
  REQUIRE(none.rows.size() == truth.steps());
  for (std::size_t k = 0; k < none.rows.size(); ++k) {
    for (std::size_t i = 0; i < truth.trackers(); ++i) {
      REQUIRE(none.rows[k].heard[i] == (k == 0));
      REQUIRE(none.rows[k].sample_age_s[i] == Approx(static_cast<double>(k) * truth.step_s));
      REQUIRE(std::isfinite(none.rows[k].estimate_m[i].x()));
    }
  }
  REQUIRE_FALSE(same_rows(reference, none));
}

TEST_CASE("radio in process: a per-hop delay of d steps fuses step k's samples at step k + d", "[sim][radio]") {
  const auto truth = short_scenario(2, 100);
  RunSettings s = settings_for(Algorithm::kHybrid, 2, 100000.0);
  s.radio.kind = radio::RadioKind::kDisk;
  s.radio.range_m = 1.0e9;  // one hop, always
  s.radio.per_hop_delay_steps = 3;
  const auto run = run_online(truth, s);
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    for (std::size_t i = 0; i < truth.trackers(); ++i) {
      // Step 0's arrive at once; step 1's at 4: nothing new at 1..3, then each step's
      // sample from 3 steps before.
      const bool fresh = k == 0 || k >= 4;
      INFO("step " << k << ", tracker " << i);
      REQUIRE(run.rows[k].heard[i] == fresh);
      const double age_s = k == 0 ? 0.0 : (k < 4 ? static_cast<double>(k) : 3.0) * truth.step_s;
      REQUIRE(run.rows[k].sample_age_s[i] == Approx(age_s));
    }
  }
}

TEST_CASE("regain in process: with every tracker heard it flies as bridge, under a lossy disk radio it does not",
          "[sim][radio][regain]") {
  const auto truth = short_scenario(3, 400);
  const auto regain = *parse_algorithm("regain");
  // Ideal radio: every tracker heard every step, the filters' 2 sigma (a few metres)
  // far below k |v|: the same plan as bridge at every step.
  REQUIRE(same_rows(run_online(truth, settings_for(regain, 2, 20000.0)),
                    run_online(truth, settings_for(Algorithm::kBridge, 2, 20000.0))));
  // The disk radio at R = 15 km loses trackers; their covariance grows and regain plans
  // on it (the scenario is one where the trackers drift apart within 400 steps).
  RunSettings a = settings_for(regain, 2, 15000.0), b = settings_for(Algorithm::kBridge, 2, 15000.0);
  a.radio.kind = b.radio.kind = radio::RadioKind::kDisk;
  a.radio.range_m = b.radio.range_m = 15000.0;
  const RunResult ra = run_online(truth, a), rb = run_online(truth, b);
  long unheard = 0;
  for (const auto& row : rb.rows) unheard += std::count(row.heard.begin(), row.heard.end(), false);
  REQUIRE(unheard > 0);
  REQUIRE_FALSE(same_rows(ra, rb));
  REQUIRE(same_rows(ra, run_online(truth, a)));  // deterministic
}
