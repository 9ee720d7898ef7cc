#pragma once
// Counts of what a step was made without: the relay's telemetry misses (a tracker's
// sample due at a step that had not arrived when it was fused, TelemetryGate::missed)
// and plan misses (a peer relay's plan it planned the step without, PlanExchange::
// missed). Per step and per source, so the end of a mission can say how many steps
// lacked something and whose part it was (README, "Data that does not arrive").
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace uavrelay::mission {

class MissTally {
 public:
  /// One step's misses: the ids (trackers, or relays 1..K) whose part it lacked. An
  /// empty list is a step without a miss. Returns the number of steps with a miss so
  /// far (0 for a step without one), for logs that thin out.
  long add(const std::vector<std::uint32_t>& ids);
  /// Steps with at least one miss.
  [[nodiscard]] long steps() const { return steps_; }
  /// Per id, the steps it was missed at.
  [[nodiscard]] const std::map<std::uint32_t, long>& by_id() const { return by_id_; }
  /// "tracker 3 at 12 steps, tracker 4 at 1 step" (`noun` names the ids); empty when
  /// nothing was missed.
  [[nodiscard]] std::string describe(std::string_view noun) const;

 private:
  long steps_ = 0;
  std::map<std::uint32_t, long> by_id_;
};

/// Whether the `n`th event of a kind is logged: the first ten, then every thousandth.
[[nodiscard]] constexpr bool log_nth(long n) { return n > 0 && (n <= 10 || n % 1000 == 0); }

}  // namespace uavrelay::mission
