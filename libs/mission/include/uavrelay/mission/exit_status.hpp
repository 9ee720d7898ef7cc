#pragma once
// One table of exit statuses for every uavrelay command (README, "Exit status").
#include <string_view>

namespace uavrelay::mission {

enum class ExitStatus : int {
  kComplete = 0,          ///< finished; every step recorded completely
  kInternalFailure = 1,   ///< a bug or an environment failure (cannot write, DDS refused)
  kUsage = 2,             ///< usage or configuration error, reported before any work starts
  kIncomplete = 3,        ///< finished, but some steps were recorded incomplete (marked in the trace)
  kAborted = 4,           ///< stopped before the end: the clock or the recorder died, quorum lost
};
/// 128 + n: stopped by signal n (130 for Ctrl-C).
inline constexpr int kSignalBase = 128;

[[nodiscard]] constexpr int code(ExitStatus s) { return static_cast<int>(s); }
/// What a status means, for logs and the launcher's last line.
[[nodiscard]] std::string_view describe_exit(int status);
/// The status of a whole mission from its parts: the worst wins (signal > aborted >
/// internal failure > incomplete > complete); usage errors come first of all.
[[nodiscard]] int worst_exit(int a, int b);

}  // namespace uavrelay::mission
