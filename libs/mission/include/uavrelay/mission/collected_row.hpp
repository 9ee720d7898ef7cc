#pragma once
// The trace row of a step the recorder collected (mission::StepCollector): each relay's
// part from what it sent, the mission's truth where a tracker's truth topic was silent,
// what the step lacks and how many relays planned it without a peer's plan. The row
// itself is sim::RowAssembler's, as in the in-process run.
#include "uavrelay/mission/collector.hpp"
#include "uavrelay/mobility/scenario.hpp"
#include "uavrelay/sim/trace_row.hpp"

namespace uavrelay::mission {

/// `truth`: the mission's trajectory (used where a truth sample did not come);
/// `uncertainty_k_s`: the relays' k (radius k |v| of each estimate); `late_columns`
/// (real time): each relay's missed telemetry as the row's late columns.
[[nodiscard]] sim::TraceRow collected_row(const CollectedStep& c, sim::RowAssembler& assembler, const mobility::Trajectory& truth,
                                          double uncertainty_k_s, bool late_columns = false);

/// The recorder's exit status: its tick source's `end_status` (0 finished), made 3 when
/// a row was recorded incomplete or the recording lacks data (a relay's last plan). A
/// mission stopped early by STOP whose rows are all complete is 0 (summary: partial).
[[nodiscard]] int recording_status(int end_status, long incomplete_steps, bool recording_incomplete);

}  // namespace uavrelay::mission
