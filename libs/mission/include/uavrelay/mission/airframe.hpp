#pragma once
// The relay airframe's record. A real airframe outlives its companion computer's
// software; the simulated one keeps its kinematic state in a file the relay rewrites
// (atomically) after every step, so a restarted relay flies on from where the
// airframe is. The record carries the step it belongs to: the state the airframe was
// in at `step` and the state it reaches at `step + 1`. A relay can be killed after
// writing the record but before the clock saw the step done, so the restarted relay
// may be asked to fly `step` again: it then starts from `at_step`, never from `next`
// (which would fly one step twice).
#include <cstdint>
#include <optional>
#include <string>

#include "uavrelay/mobility/relay.hpp"

namespace uavrelay::mission {

struct AirframeRecord {
  std::int64_t step = 0;          ///< the step `at_step` belongs to
  mobility::RelayState at_step;   ///< where the airframe was at `step`
  mobility::RelayState next;      ///< where it is at `step + 1` (the command of `step`, flown)
};

/// One line, exact (17 significant digits): "v2 step x y heading speed x y heading speed".
[[nodiscard]] std::string format_airframe(const AirframeRecord& r);
/// Parses format_airframe's line; nullopt for anything else (an old or torn file).
[[nodiscard]] std::optional<AirframeRecord> parse_airframe(const std::string& text);

enum class ResumeKind {
  kRepeatStep,  ///< asked for `step` again: from `at_step`, the step is flown once
  kNextStep,    ///< asked for `step + 1`: from `next`, as if never stopped
  kHeld,        ///< asked for a later step: the airframe held `next` while no software flew it
  kBefore,      ///< asked for a step before `step` (a restarted clock): from `at_step`, held
};
struct ResumePoint {
  mobility::RelayState state;  ///< the state to fly `tick_step` from
  ResumeKind kind;
};
/// Where a restarted relay flies step `tick_step` from.
[[nodiscard]] ResumePoint resume_from(const AirframeRecord& r, std::int64_t tick_step);
[[nodiscard]] const char* to_string(ResumeKind k);

}  // namespace uavrelay::mission
