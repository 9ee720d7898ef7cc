#pragma once
// Shared command-line conventions of every uavrelay command: --help from CLI11 and
// the exit statuses of uavrelay::mission (README, "Exit status"): 0 complete, 1
// internal failure, 2 usage or configuration error (the message names
// file:line:column and key), 3 completed with incomplete steps, 4 aborted, 128 + n
// on signal n.
#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>

#include "uavrelay/mission/exit_status.hpp"

namespace uavrelay::cli {

inline constexpr int kExitOk = mission::code(mission::ExitStatus::kComplete);
inline constexpr int kExitFailure = mission::code(mission::ExitStatus::kInternalFailure);
inline constexpr int kExitUsage = mission::code(mission::ExitStatus::kUsage);
inline constexpr int kExitIncomplete = mission::code(mission::ExitStatus::kIncomplete);
inline constexpr int kExitAborted = mission::code(mission::ExitStatus::kAborted);

/// A usage error found while running (exit 2), such as a mission already running.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Validator for strictly positive numbers with a readable message.
inline const CLI::Validator kPositive(
    [](std::string& value) -> std::string {
      try {
        std::size_t used = 0;
        const double v = std::stod(value, &used);
        if (used == value.size() && v > 0.0 && v < 1e300) return {};
      } catch (const std::exception&) {
      }
      return "must be a number > 0, got '" + value + "'";
    },
    "> 0");

/// Parses argv into `app`, then runs `body`, mapping errors to exit codes.
int run_cli(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

/// True when standard error is a terminal (progress lines are shown only then).
bool stderr_is_tty();

}  // namespace uavrelay::cli
