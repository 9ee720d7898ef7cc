#pragma once
// Outputs shared by uavrelay-experiment and uavrelay-recorder: summary rows, trace
// files and the Table I report (formats in README.md, "Experiments").
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "uavrelay/sim/run.hpp"

namespace uavrelay::sim {

/// Keys and totals of one run (one summary.csv row).
struct SummaryRow {
  std::string scenario;
  double range_m = 0.0;
  std::string algorithm;
  int horizon = 1;
  RunSummary totals;
};

inline constexpr const char* kSummaryHeader =
    "scenario,range_m,algorithm,horizon,steps,star_connected_steps,graph_connected_steps,"
    "star_feasible_steps,graph_feasible_steps,plan_ms_median,plan_ms_max";

[[nodiscard]] std::string summary_line(const SummaryRow& r);
/// Trace file name: <scenario>_<range_km>_<algorithm>_F<horizon>.csv
[[nodiscard]] std::string trace_name(const SummaryRow& r);
void write_trace_header(std::ostream& out, std::size_t trackers);
void write_trace_row(std::ostream& out, const TraceRow& row);
void write_trace(std::ostream& out, const RunResult& run, std::size_t trackers);

/// table.md: per range, connected minutes (graph and star) per algorithm x horizon
/// averaged over scenarios, improvement over the baseline, relative connectivity.
[[nodiscard]] std::string table_markdown(const std::vector<SummaryRow>& rows, double step_s,
                                         const std::string& preset);

}  // namespace uavrelay::sim
