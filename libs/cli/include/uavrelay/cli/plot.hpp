#pragma once
// Figures are drawn by small matplotlib scripts shipped with the binaries
// (scripts/plot/, installed to <prefix>/share/uavrelay/plot). The interpreter is
// $UAVRELAY_PYTHON, else /usr/bin/python3 (Debian's, which has python3-matplotlib).
#include <string>
#include <vector>

namespace uavrelay::cli {

/// Runs plot script `name` (e.g. "estimator_rmse.py") with `args`; returns true on
/// success. On failure a warning is printed and the caller carries on: the CSV is
/// the primary output.
bool run_plot(const std::string& argv0, const std::string& name, const std::vector<std::string>& args);

}  // namespace uavrelay::cli
