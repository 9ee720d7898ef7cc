#include "uavrelay/mission/collected_row.hpp"

#include "uavrelay/mission/exit_status.hpp"

namespace uavrelay::mission {

sim::TraceRow collected_row(const CollectedStep& c, sim::RowAssembler& assembler, const mobility::Trajectory& truth,
                            double uncertainty_k_s, bool late_columns) {
  const std::size_t relays = c.relay.size(), n = c.truth.size();
  std::vector<sim::RelayPart> parts(relays);
  for (std::size_t k = 0; k < relays; ++k) {
    if (c.relay[k]) parts[k].state = c.relay[k]->state;
    parts[k].estimates.resize(n);
    if (late_columns) {
      parts[k].late.assign(n, false);
      if (c.relay[k]) {
        for (const auto id : c.relay[k]->missed) {
          for (std::size_t i = 0; i < n; ++i) parts[k].late[i] = parts[k].late[i] || truth.ids.at(i) == id;
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (const auto& e = c.estimates[k][i]) {
        parts[k].estimates[i] = sim::EstimatePart{e->position_m, uncertainty_k_s * e->velocity_mps.norm(), e->heard, e->sample_age_s};
      }
    }
  }
  std::vector<mobility::Vec2> truth_m = truth.positions_at(static_cast<std::size_t>(c.step));
  for (std::size_t i = 0; i < n; ++i) {
    if (c.truth[i]) truth_m[i] = c.truth[i]->position_m;
  }
  sim::TraceRow r = assembler.row(static_cast<int>(c.step), static_cast<double>(c.step) * truth.step_s, std::move(truth_m), parts);
  r.missing = c.missing;
  for (const auto& st : c.relay) r.plans_missed += st && !st->missed_plans.empty() ? 1 : 0;  // (an event in real time)
  return r;
}

int recording_status(int end_status, long incomplete_steps, bool recording_incomplete) {
  if (end_status == code(ExitStatus::kComplete) && (incomplete_steps > 0 || recording_incomplete)) return code(ExitStatus::kIncomplete);
  return end_status;
}

}  // namespace uavrelay::mission
