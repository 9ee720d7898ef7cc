#pragma once
// Outputs shared by uavrelay-experiment and uavrelay-recorder: summary rows, trace
// files and the Table I report (formats in README.md, "Experiments").
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uavrelay/sim/run.hpp"

namespace uavrelay::sim {

/// Keys and totals of one run (one summary.csv row).
/// How a run ended (summary.csv column `status`).
enum class RunStatus { kComplete, kIncomplete, kPartial };
[[nodiscard]] const char* to_string(RunStatus s);

struct SummaryRow {
  std::string scenario;
  double range_m = 0.0;
  std::string algorithm;
  int horizon = 1;
  RunSummary totals;
  /// complete: every step recorded completely; incomplete: some rows marked
  /// (totals.incomplete_steps); partial: the run was stopped before its last step.
  RunStatus status = RunStatus::kComplete;
};

/// Formats, versioned together and documented in docs/formats.md. A change to a
/// column is a deliberate, documented change of these numbers (and of the golden
/// trace, tests/data/golden_trace.csv).
inline constexpr int kTraceSchemaVersion = 4;
inline constexpr const char* kSummaryHeader =
    "scenario,range_m,algorithm,horizon,steps,star_connected_steps,graph_connected_steps,"
    "star_feasible_steps,graph_feasible_steps,plan_ms_median,plan_ms_max,incomplete_steps,outages,regained_outages,"
    "reconnect_steps,plans_missed,status,trace_schema";

[[nodiscard]] std::string summary_line(const SummaryRow& r);

/// outages.csv: one row per outage (find_outages) of every run, in grid order, keyed
/// like summary.csv; `regained` is 1 when the network reconnected, 0 when the run
/// ended in the outage.
inline constexpr const char* kOutagesHeader = "scenario,range_m,algorithm,horizon,first_step,steps,regained,feasible_steps";
[[nodiscard]] std::string outage_line(const SummaryRow& run, const Outage& o);
/// The run keys of an outages.csv or summary.csv line: its first four fields.
[[nodiscard]] std::string run_key(const std::string& line);
/// Parses one summary_line (the inverse, to the printed precision); nullopt if it
/// is not one (wrong column count, not numbers where numbers belong).
[[nodiscard]] std::optional<SummaryRow> parse_summary_line(const std::string& line);
/// The header line of the trace of `trackers` trackers. With several relays, after
/// relay 1's columns: relay_alive, then relay<k>_x_m, _y_m, _heading_rad, _speed_mps,
/// _alive for k = 2..K (one relay: no such column, the trace as before). `late`
/// (real-time recordings): tracker<i>_late (and relay<k>_tracker<i>_late with several
/// relays) before complete,missing; write_trace_row writes them when TraceRow::late is
/// not empty.
[[nodiscard]] std::string trace_header(std::size_t trackers, std::size_t relays = 1, bool late = false);
/// Trace file name: <scenario>_<range_km>_<algorithm>_F<horizon>.csv, with _<radio>
/// before .csv when the radio model is not ideal (runs of two radios never collide).
[[nodiscard]] std::string trace_name(const SummaryRow& r, std::string_view radio = "ideal");
/// What trace_name's `radio` tag is for a run: the radio's name, and with K relays
/// "K2" ("K2-joint" for the centralised reference) after it ("disk_K2"; ideal: "K2"),
/// so grids of both never collide. The experiment and the recorder name alike.
[[nodiscard]] std::string trace_tag(std::string_view radio, int relays, Coordination coordination);
void write_trace_header(std::ostream& out, std::size_t trackers, std::size_t relays = 1, bool late = false);
void write_trace_row(std::ostream& out, const TraceRow& row);
void write_trace(std::ostream& out, const RunResult& run, std::size_t trackers);

/// table.md: per range, connected minutes (graph and star) per algorithm x horizon
/// averaged over scenarios, improvement over the baseline, relative connectivity.
[[nodiscard]] std::string table_markdown(const std::vector<SummaryRow>& rows, double step_s,
                                         const std::string& preset);

}  // namespace uavrelay::sim
