#include "uavrelay/sim/trace_row.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/sim/scoring.hpp"

namespace uavrelay::sim {

TraceRow RowAssembler::row(int step, double t_s, std::vector<Vec2> truth_m, const std::vector<RelayPart>& relays) {
  const std::size_t K = last_.size(), N = truth_m.size();
  if (relays.size() != K) throw std::invalid_argument("RowAssembler::row: one part per relay");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  TraceRow r;
  r.step = step;
  r.t_s = t_s;
  std::vector<Vec2> live;
  std::size_t lead = K;  // the first live relay
  for (std::size_t k = 0; k < K; ++k) {
    const bool alive = relays[k].state.has_value();
    if (alive) last_[k] = relays[k].state;
    if (fleet_) {
      if (alive) {
        live.push_back(last_[k]->position_m);
        if (lead == K) lead = k;
      } else if (last_[k]) {
        last_[k]->speed_mps = 0.0;  // loitering where it was
      }
      r.relays.push_back(last_[k].value_or(mobility::RelayState{}));
      r.relay_alive.push_back(alive);
    }
  }
  if (!fleet_) lead = 0;  // one relay: whatever of it came
  r.relay = fleet_ ? r.relays.front() : last_.front().value_or(mobility::RelayState{});
  r.estimate_m.assign(N, Vec2::Constant(kNaN));
  r.estimate_radius_m.assign(N, kNaN);
  r.heard.assign(N, false);
  r.sample_age_s.assign(N, kNaN);
  if (lead < K) {
    for (std::size_t i = 0; i < N && i < relays[lead].estimates.size(); ++i) {
      if (const auto& e = relays[lead].estimates[i]) {
        r.estimate_m[i] = e->position_m;
        r.estimate_radius_m[i] = e->radius_m;
        r.heard[i] = e->heard;
        r.sample_age_s[i] = e->sample_age_s;
      }
    }
  }
  if (fleet_) {  // what every relay heard (a dead relay: not heard, no age)
    r.relay_heard.assign(K, std::vector<bool>(N, false));
    r.relay_age_s.assign(K, std::vector<double>(N, kNaN));
    for (std::size_t k = 0; k < K; ++k) {
      if (!relays[k].state) continue;
      for (std::size_t i = 0; i < N && i < relays[k].estimates.size(); ++i) {
        if (const auto& e = relays[k].estimates[i]) {
          r.relay_heard[k][i] = e->heard;
          r.relay_age_s[k][i] = e->sample_age_s;
        }
      }
    }
  }
  const bool late_columns = std::any_of(relays.begin(), relays.end(), [](const RelayPart& p) { return !p.late.empty(); });
  if (late_columns) {
    const auto late_of = [&](std::size_t k) {
      std::vector<bool> v(N, false);
      for (std::size_t i = 0; i < N && i < relays[k].late.size(); ++i) v[i] = relays[k].late[i];
      return v;
    };
    r.late = lead < K ? late_of(lead) : std::vector<bool>(N, false);
    if (fleet_) {
      for (std::size_t k = 0; k < K; ++k) r.relay_late.push_back(relays[k].state ? late_of(k) : std::vector<bool>(N, false));
    }
  }
  r.truth_m = std::move(truth_m);
  r.score = fleet_ ? score_fleet(live, r.truth_m, range_m_) : score_step(r.relay.position_m, r.truth_m, range_m_);
  return r;
}

}  // namespace uavrelay::sim
