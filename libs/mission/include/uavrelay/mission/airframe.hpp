#pragma once
// The relay airframe's record. A real airframe outlives its companion computer's
// software; the simulated one keeps its kinematic state in a file the relay rewrites
// (atomically) after every step, so a restarted relay flies on from where the
// airframe is. The record carries the step it belongs to: the state the airframe was
// in at `step` and the state it reaches at `step + 1`. A relay can be killed after
// writing the record but before the clock saw the step done, so the restarted relay
// may be asked to fly `step` again: it then starts from `at_step`, never from `next`
// (which would fly one step twice).
//
// The record also names the mission run it belongs to (the clock's run id, the
// scenario and the noise seed): a relay resumes only its own run's record, so a new
// mission launched with an earlier one's `out` starts fresh instead of flying on from
// where the other mission's airframe was.
#include <cstdint>
#include <optional>
#include <string>

#include "uavrelay/mobility/relay.hpp"

namespace uavrelay::mission {

/// Which mission run a record belongs to.
struct MissionRun {
  std::uint64_t id = 0;      ///< ClockTick.run_id, drawn by the clock at its start
  std::string scenario;      ///< the mission's scenario id (whitespace is written as '_')
  std::uint64_t seed = 0;    ///< the mission's noise seed
};
/// What differs between two runs ("run 1f… vs 2a…, scenario 5 vs 6"); empty: the same run.
[[nodiscard]] std::string run_differences(const MissionRun& record, const MissionRun& now);

struct AirframeRecord {
  MissionRun run;                 ///< the run that wrote it
  std::int64_t step = 0;          ///< the step `at_step` belongs to
  mobility::RelayState at_step;   ///< where the airframe was at `step`
  mobility::RelayState next;      ///< where it is at `step + 1` (the command of `step`, flown)
};

/// One line, exact (17 significant digits):
/// "v3 run_id(hex) scenario seed step x y heading speed x y heading speed".
[[nodiscard]] std::string format_airframe(const AirframeRecord& r);
/// Parses format_airframe's line; nullopt for anything else (a torn file, or v2's, which
/// named no run: not resumed).
[[nodiscard]] std::optional<AirframeRecord> parse_airframe(const std::string& text);

enum class ResumeKind {
  kRepeatStep,  ///< asked for `step` again: from `at_step`, the step is flown once
  kNextStep,    ///< asked for `step + 1`: from `next`, as if never stopped
  kHeld,        ///< asked for a later step: the airframe held `next` while no software flew it
  kBefore,      ///< asked for a step before `step` (the record is ahead of the clock): from `at_step`, held
};
struct ResumePoint {
  mobility::RelayState state;  ///< the state to fly `tick_step` from
  ResumeKind kind;
};
/// Where a restarted relay flies step `tick_step` from (a record of the same run:
/// run_differences is empty).
[[nodiscard]] ResumePoint resume_from(const AirframeRecord& r, std::int64_t tick_step);
[[nodiscard]] const char* to_string(ResumeKind k);

}  // namespace uavrelay::mission
