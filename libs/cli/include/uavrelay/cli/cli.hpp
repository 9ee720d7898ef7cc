#pragma once
// Shared command-line conventions of every uavrelay command: --help from CLI11 and
// the exit statuses of uavrelay::mission (README, "Exit status"): 0 complete, 1
// internal failure, 2 usage or configuration error (the message names
// file:line:column and key), 3 completed with incomplete steps, 4 aborted, 128 + n
// on signal n.
#include <CLI/CLI.hpp>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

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

/// Validator for a finite number within [lo, hi] (config::limits), with the unit in the
/// message: "nan", "inf" and trailing text are refused too.
inline CLI::Validator in_range(double lo, double hi, const std::string& unit = "") {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]" << (unit.empty() ? "" : " " + unit);
  const std::string text = range.str();
  return CLI::Validator(
      [lo, hi, text](std::string& value) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(value, &used);
          if (used == value.size() && v >= lo && v <= hi) return {};
        } catch (const std::exception&) {
        }
        return "must be a number within " + text + ", got '" + value + "'";
      },
      text);
}

/// Validator for a path option that must name something: "" is not "the default".
inline const CLI::Validator kNonEmpty(
    [](std::string& value) -> std::string { return value.empty() ? "must name a directory or file, got ''" : std::string(); },
    "PATH");

/// A comma-separated option meant as a set: an empty item ("1,,2") or a repeated one
/// is a usage error (CLI::ValidationError, exit 2) naming the option and the item.
template <class T>
void require_set(const std::string& option, const std::vector<T>& items) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if constexpr (std::is_same_v<T, std::string>) {
      if (items[i].empty()) throw CLI::ValidationError(option, "item " + std::to_string(i + 1) + " is empty");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (items[i] == items[j]) {
        std::ostringstream v;
        v << items[i];
        throw CLI::ValidationError(option, "'" + v.str() + "' is given twice");
      }
    }
  }
}

/// CLI11 drops empty items of a delimited option ("1,,2" reads as 1, 2): refuse them in
/// the raw arguments (`--opt VALUE` or `--opt=VALUE`) instead (CLI::ValidationError).
inline void require_no_empty_items(int argc, char** argv, const std::vector<std::string>& options, char delimiter = ',') {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    for (const auto& o : options) {
      std::string value;
      if (a == o && i + 1 < argc) {
        value = argv[i + 1];
      } else if (a.rfind(o + "=", 0) == 0) {
        value = a.substr(o.size() + 1);
      } else {
        continue;
      }
      const std::string d(1, delimiter);
      if (value.empty() || value.front() == delimiter || value.back() == delimiter || value.find(d + d) != std::string::npos) {
        throw CLI::ValidationError(o, "'" + value + "' has an empty item");
      }
    }
  }
}

/// Creates `dir` (and parents) and checks a file can be written in it; otherwise a usage
/// error (CLI::ValidationError, exit 2) naming `option` and why, before any work.
void require_writable_dir(const std::string& option, const std::string& dir);

/// Parses argv into `app`, then runs `body`, mapping errors to exit codes (an
/// exhausted memory is a clear message, exit 1).
int run_cli(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

/// True when standard error is a terminal (progress lines are shown only then).
bool stderr_is_tty();

}  // namespace uavrelay::cli
