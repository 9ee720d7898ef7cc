#include "uavrelay/sim/run.hpp"

#include "uavrelay/sim/trace_row.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace uavrelay::sim {
namespace {

std::vector<Vec2> truth_at(const mobility::Trajectory& t, std::size_t k) { return t.positions_at(k); }

bool stopped(const std::atomic<bool>* stop) { return stop != nullptr && stop->load(std::memory_order_relaxed); }
// Marks `out` interrupted when the stop flag is set (the engines' per-step check).
bool stop_here(const std::atomic<bool>* stop, RunResult& out) {
  out.interrupted = out.interrupted || stopped(stop);
  return out.interrupted;
}

// A relay's estimates in roster order, as the row takes them: position and radius k |v|
// (trackers it does not know yet: NaN), whether it fused this step's sample, and the
// age of the newest it fused.
std::vector<std::optional<EstimatePart>> estimate_parts(const mobility::Trajectory& truth, const RelayStep& s,
                                                        const estimation::FilterBank& bank, const std::vector<bool>& heard,
                                                        double t_s, double k_s) {
  std::vector<std::optional<EstimatePart>> out(truth.trackers(), EstimatePart{});
  for (std::size_t j = 0; j < s.ids.size(); ++j) {
    const auto it = std::find(truth.ids.begin(), truth.ids.end(), s.ids[j]);
    if (it == truth.ids.end()) continue;
    auto& e = *out[static_cast<std::size_t>(it - truth.ids.begin())];
    e.position_m = s.estimates[j].position_m().head<2>();
    e.radius_m = k_s * s.estimates[j].velocity_mps().head<2>().norm();
  }
  for (std::size_t i = 0; i < truth.trackers(); ++i) {
    out[i]->heard = heard[i];
    out[i]->sample_age_s = sample_age_s(bank, truth.ids[i], t_s);
  }
  return out;
}

// Samples in flight to one relay: arrival step -> (tracker index, sample), in the order sent.
using InFlight = std::map<std::size_t, std::vector<std::pair<std::size_t, estimation::TelemetrySample>>>;

// Fuses the samples due at step k in tracker order; heard[i] when one of tracker i's was accepted.
void fuse_due(InFlight& in_flight, std::size_t k, RelayNode& relay, std::vector<bool>& heard) {
  if (auto due = in_flight.find(k); due != in_flight.end()) {
    std::stable_sort(due->second.begin(), due->second.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [i, sample] : due->second) heard[i] = estimation::accepted(relay.ingest(sample)) || heard[i];
    in_flight.erase(due);
  }
}

// One relay from step `from` on, the one-relay loop: its samples as the radio delivers
// them (in flight: `in_flight`), then its step. `relay_before_m`: where it was after
// step from - 1 (not read at step 0). Rows from `from` on.
RunResult fly_alone(const mobility::Trajectory& truth, const RunSettings& settings, RelayNode& relay, std::vector<TrackerNode>& trackers,
                    InFlight& in_flight, std::size_t from, const Vec2& relay_before_m, const WallClock& clock,
                    const std::atomic<bool>* stop) {
  const RelaySettings& rs = relay.settings();
  const radio::Radio link(settings.radio);
  RowAssembler rows(1, rs.range_m, false);
  RunResult out;
  out.rows.reserve(truth.steps() - from);
  for (std::size_t k = from; k < truth.steps(); ++k) {
    if (stop_here(stop, out)) break;
    const double t = static_cast<double>(k) * truth.step_s;
    std::vector<bool> heard(trackers.size());
    std::vector<Vec2> truth_k = truth_at(truth, k);
    const auto d = radio::step_deliveries(link, static_cast<std::int64_t>(k), k > from ? out.rows.back().relay.position_m : relay_before_m,
                                          truth_k);
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      const auto sample = trackers[i].sense(truth.states[k][i], t);
      if (d[i].delivered) in_flight[k + static_cast<std::size_t>(d[i].delay_steps)].emplace_back(i, sample);
    }
    fuse_due(in_flight, k, relay, heard);
    const double t0 = clock ? clock() : 0.0;
    const RelayStep s = relay.step(t);
    if (clock) out.plan_ms.push_back(1000.0 * (clock() - t0));
    std::vector<RelayPart> parts(1);
    parts[0].state = s.state;
    parts[0].estimates = estimate_parts(truth, s, relay.bank(), heard, t, rs.uncertainty_k_s);
    out.rows.push_back(rows.row(static_cast<int>(k), t, std::move(truth_k), parts));
  }
  return out;
}

// Where the fleet hands over to one relay alone (run_alone_from).
struct AloneFrom {
  std::size_t relay;
  std::size_t step;
};

// Several relays (sim/fleet.hpp): each relay its own node, fed what the radio delivers
// to it (radio::step_deliveries_to_relays: the ideal radio, every sample at once).
RunResult run_fleet(const mobility::Trajectory& truth, const RunSettings& settings, const WallClock& clock,
                    const std::atomic<bool>* stop, std::optional<AloneFrom> alone) {
  const FleetSettings& fleet = settings.fleet;
  if (fleet.relays < 1) throw std::invalid_argument("run_online: at least one relay");
  if (fleet.coordination == Coordination::kJoint && fleet.relays != 2) {
    throw std::invalid_argument("run_online: joint coordination plans exactly two relays");
  }
  const auto K = static_cast<std::size_t>(fleet.relays);
  RelaySettings rs = settings.relay;
  rs.step_s = truth.step_s;
  std::vector<RelayNode> relays;
  for (std::size_t r = 0; r < K; ++r) relays.emplace_back(rs, truth.ids);
  std::vector<TrackerNode> trackers;
  for (mobility::UavId id : truth.ids) trackers.emplace_back(id, settings.sensors, settings.seed);
  std::vector<AnnouncedPlan> board(K);
  RowAssembler rows(K, rs.range_m, true);  // (a dead relay's airframe loiters where it was)
  const radio::Radio link(settings.radio);
  std::vector<InFlight> in_flight(K);
  std::vector<std::optional<Vec2>> relay_before(K);  // where each live relay was after the last step
  RunResult out;
  out.rows.reserve(truth.steps());
  for (std::size_t k = 0; k < truth.steps(); ++k) {
    if (stop_here(stop, out)) break;
    if (alone && k == alone->step) {
      return fly_alone(truth, settings, relays[alone->relay], trackers, in_flight[alone->relay], k, *relay_before[alone->relay], clock, stop);
    }
    const double t = static_cast<double>(k) * truth.step_s;
    const auto step = static_cast<std::int64_t>(k);
    for (std::size_t r = 0; r < K; ++r) {
      const auto dies = fleet.dies_at_step.find(static_cast<int>(r + 1));
      board[r].alive = dies == fleet.dies_at_step.end() || step < dies->second;
    }
    std::vector<std::vector<bool>> heard(K, std::vector<bool>(trackers.size()));  // [relay][tracker]
    std::vector<Vec2> truth_k = truth_at(truth, k);
    for (std::size_t r = 0; r < K; ++r) {
      if (!board[r].alive) relay_before[r].reset();  // (a dead relay neither hears nor forwards)
      if (k == 0 && board[r].alive) relay_before[r] = Vec2::Zero();  // (not read at step 0: every sample arrives)
    }
    const auto d = radio::step_deliveries_to_relays(link, step, relay_before, truth_k);
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      const auto sample = trackers[i].sense(truth.states[k][i], t);
      for (std::size_t r = 0; r < K; ++r) {
        if (board[r].alive && d[r][i].delivered) in_flight[r][k + static_cast<std::size_t>(d[r][i].delay_steps)].emplace_back(i, sample);
      }
    }
    for (std::size_t r = 0; r < K; ++r) {
      if (board[r].alive) fuse_due(in_flight[r], k, relays[r], heard[r]);
    }
    const double t0 = clock ? clock() : 0.0;
    std::vector<RelayStep> steps(K);
    if (fleet.coordination == Coordination::kJoint && board[0].alive && board[1].alive) {
      steps[0] = relays[0].step_joint(t, relays[1], steps[1]);
      for (std::size_t r = 0; r < K; ++r) board[r] = announce(steps[r], step);
    } else {
      for (std::size_t r = 0; r < K; ++r) {
        if (!board[r].alive) continue;
        steps[r] = relays[r].step(t, {}, peers_for(r, step, board));
        board[r] = announce(steps[r], step);
      }
    }
    if (clock) out.plan_ms.push_back(1000.0 * (clock() - t0));
    std::vector<RelayPart> parts(K);
    for (std::size_t r = 0; r < K; ++r) {
      if (!board[r].alive) continue;  // (it ingested nothing: not heard, no age)
      relay_before[r] = steps[r].state.position_m;
      parts[r].state = steps[r].state;
      parts[r].estimates = estimate_parts(truth, steps[r], relays[r].bank(), heard[r], t, rs.uncertainty_k_s);
    }
    TraceRow row = rows.row(static_cast<int>(k), t, std::move(truth_k), parts);
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace

RunResult run_online(const mobility::Trajectory& truth, const RunSettings& settings,
                     const WallClock& clock, const std::atomic<bool>* stop) {
  if (truth.steps() == 0 || truth.trackers() == 0) throw std::invalid_argument("run_online: empty trajectory");
  if (settings.fleet.relays != 1 || !settings.fleet.dies_at_step.empty()) return run_fleet(truth, settings, clock, stop, std::nullopt);
  RelaySettings rs = settings.relay;
  rs.step_s = truth.step_s;
  RelayNode relay(rs, truth.ids);
  std::vector<TrackerNode> trackers;
  for (mobility::UavId id : truth.ids) trackers.emplace_back(id, settings.sensors, settings.seed);
  InFlight in_flight;
  return fly_alone(truth, settings, relay, trackers, in_flight, 0, Vec2::Zero(), clock, stop);
}

RunResult run_alone_from(const mobility::Trajectory& truth, const RunSettings& settings, std::size_t survivor, std::size_t from_step,
                         const WallClock& clock, const std::atomic<bool>* stop) {
  if (truth.steps() == 0 || truth.trackers() == 0) throw std::invalid_argument("run_alone_from: empty trajectory");
  if (settings.fleet.relays < 2 || survivor >= static_cast<std::size_t>(settings.fleet.relays)) {
    throw std::invalid_argument("run_alone_from: a survivor among two relays or more");
  }
  if (from_step < 1 || from_step >= truth.steps()) throw std::invalid_argument("run_alone_from: a step within the run, after the first");
  const auto dies = settings.fleet.dies_at_step.find(static_cast<int>(survivor + 1));
  if (dies != settings.fleet.dies_at_step.end() && static_cast<std::size_t>(dies->second) <= from_step) {
    throw std::invalid_argument("run_alone_from: the survivor must be alive at from_step");
  }
  return run_fleet(truth, settings, clock, stop, AloneFrom{survivor, from_step});
}

double sample_age_s(const estimation::FilterBank& bank, mobility::UavId id, double t_s) {
  const auto last = bank.last_stamp_s(id);
  return last ? t_s - *last : std::numeric_limits<double>::quiet_NaN();
}

AveragedEstimates averaged_estimates(const mobility::Trajectory& truth, const SensorSettings& sensors,
                                     const estimation::KalmanModel& filter, int runs,
                                     std::uint64_t seed) {
  if (runs < 1) throw std::invalid_argument("averaged_estimates: runs must be >= 1");
  const std::size_t K = truth.steps(), N = truth.trackers();
  AveragedEstimates a;
  a.position_m.assign(K, std::vector<Vec2>(N, Vec2::Zero()));
  a.velocity_mps.assign(K, std::vector<Vec2>(N, Vec2::Zero()));
  for (int m = 0; m < runs; ++m) {
    const std::uint64_t run_seed = derive_seed(seed, static_cast<std::uint64_t>(m));
    for (std::size_t i = 0; i < N; ++i) {
      TrackerNode node(truth.ids[i], sensors, run_seed);
      estimation::KalmanFilter kf(filter);
      estimation::Vec3 last_accel = estimation::Vec3::Zero();
      for (std::size_t k = 0; k < K; ++k) {
        const auto z = node.sense(truth.states[k][i], static_cast<double>(k) * truth.step_s);
        if (k == 0) {
          kf.initialize(z.position_m, z.velocity_mps);
        } else {
          kf.predict(truth.step_s, last_accel);
          kf.update(z.position_m, z.velocity_mps);
        }
        last_accel = z.accel_mps2;
        a.position_m[k][i] += kf.estimate().position_m().head<2>() / runs;
        a.velocity_mps[k][i] += kf.estimate().velocity_mps().head<2>() / runs;
      }
    }
  }
  return a;
}

RunResult run_paper(const mobility::Trajectory& truth, const AveragedEstimates& est,
                    const RelaySettings& relay, const WallClock& clock, const std::atomic<bool>* stop) {
  const std::size_t K = truth.steps(), N = truth.trackers();
  if (K == 0 || N == 0) throw std::invalid_argument("run_paper: empty trajectory");
  if (est.position_m.size() != K || est.velocity_mps.size() != K) {
    throw std::invalid_argument("run_paper: estimates must cover every step");
  }
  relay.controls.validate();
  const int F = relay.horizon_steps;
  planning::PlannerSettings ps;
  ps.range_m = relay.range_m;
  ps.step_s = truth.step_s;
  ps.controls = relay.controls;
  ps.method = planning::SearchMethod::kGreedySpeed;
  ps.single_hop_aggregation = planning::SingleHopAggregation::kMin;
  const planning::AlgorithmInfo& algorithm = relay.algorithm.info();
  const auto planner = make_planner(relay.algorithm, ps);

  RunResult out;
  mobility::RelayState state{planning::center_of_mass(est.position_m[0]), relay.start_heading_rad, 0.0};
  std::vector<mobility::RelayState> block;  // the F waypoints being flown
  std::size_t block_pos = 0;
  for (std::size_t k = 0; k < K; ++k) {
    if (stop_here(stop, out)) break;
    const double t0 = clock ? clock() : 0.0;
    if (algorithm.centroid) {
      state.position_m = planning::center_of_mass(est.position_m[k]);
    }
    TraceRow row;
    row.step = static_cast<int>(k);
    row.t_s = static_cast<double>(k) * truth.step_s;
    row.relay = state;
    row.truth_m = truth_at(truth, k);
    row.estimate_m = est.position_m[k];
    for (const Vec2& v : est.velocity_mps[k]) row.estimate_radius_m.push_back(relay.uncertainty_k_s * v.norm());
    row.score = score_step(state.position_m, est.position_m[k], relay.range_m);  // authors score on estimates
    row.heard.assign(truth.trackers(), true);  // the authors' model: every estimate is current
    row.sample_age_s.assign(truth.trackers(), 0.0);
    if (!algorithm.centroid) {
      if (block_pos == block.size()) {  // plan a new block of F steps
        planning::HorizonPrediction pred;
        for (int tau = 1; tau <= F; ++tau) {
          // Perfect look-ahead with the one-step offset of the authors' code.
          const std::size_t at = std::min(K - 1, k + static_cast<std::size_t>(tau - 1));
          pred.centers_m.push_back(est.position_m[at]);
          std::vector<double> r;
          for (const Vec2& v : est.velocity_mps[at]) r.push_back(relay.uncertainty_k_s * v.norm());
          pred.radii_m.push_back(std::move(r));
        }
        if (algorithm.lookahead) {  // perfect look-ahead here too
          const auto ahead = static_cast<std::size_t>(std::llround(relay.bridge_lookahead_s / truth.step_s));
          pred.lookahead_centers_m = est.position_m[std::min(K - 1, k + ahead)];
        }
        block = planner->plan(state, pred, ps).waypoints;
        block_pos = 0;
      }
      state = block[block_pos++];
    }
    if (clock) out.plan_ms.push_back(1000.0 * (clock() - t0));
    out.rows.push_back(std::move(row));
  }
  return out;
}

void RunTally::add(const TraceRow& r) {
  RunSummary& s = totals_;
  ++s.steps;
  s.star_connected_steps += r.score.star_connected ? 1 : 0;
  s.graph_connected_steps += r.score.graph_connected ? 1 : 0;
  s.star_feasible_steps += r.score.star_feasible ? 1 : 0;
  s.graph_feasible_steps += r.score.graph_feasible ? 1 : 0;
  s.incomplete_steps += r.missing.empty() ? 0 : 1;
  s.plans_missed += r.plans_missed;
  last_step_ = r.step;
  // Outages: maximal runs of steps whose network is not connected.
  if (r.score.graph_connected) {
    if (in_outage_) {
      outages_.back().regained = true;
      ++s.regained_outages;
      s.reconnect_steps += outages_.back().steps;
    }
    in_outage_ = false;
    return;
  }
  if (!in_outage_) {
    outages_.push_back(Outage{r.step, 0, false, 0});
    ++s.outages;
  }
  in_outage_ = true;
  ++outages_.back().steps;
  outages_.back().feasible_steps += r.score.graph_feasible ? 1 : 0;
}

RunSummary RunTally::summary(const std::vector<double>& plan_ms) const {
  RunSummary s = totals_;
  if (!plan_ms.empty()) {
    std::vector<double> t = plan_ms;
    const auto mid = t.begin() + static_cast<long>(t.size() / 2);
    std::nth_element(t.begin(), mid, t.end());
    s.plan_ms_median = *mid;
    if (t.size() % 2 == 0) {  // even count: the mean of the two middle values
      s.plan_ms_median = 0.5 * (s.plan_ms_median + *std::max_element(t.begin(), mid));
    }
    s.plan_ms_max = *std::max_element(t.begin(), t.end());
  }
  return s;
}

RunSummary summarize(const RunResult& run) {
  RunTally tally;
  for (const TraceRow& r : run.rows) tally.add(r);
  return tally.summary(run.plan_ms);
}

std::vector<Outage> find_outages(const RunResult& run) {
  RunTally tally;
  for (const TraceRow& r : run.rows) tally.add(r);
  return tally.outages();
}

}  // namespace uavrelay::sim
