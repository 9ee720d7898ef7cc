#pragma once
// Shared command-line conventions of the uavrelay tools: --help from CLI11, exit 0
// on success, 2 on usage or configuration errors (the message names file:line:column
// and key), 1 on any other failure.
#include <CLI/CLI.hpp>
#include <functional>

namespace uavrelay::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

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

}  // namespace uavrelay::tools
