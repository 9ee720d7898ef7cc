#include "uavrelay/sim/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <cmath>
#include <limits>

#include "uavrelay/sim/algorithm.hpp"

namespace uavrelay::sim {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kComplete: return "complete";
    case RunStatus::kIncomplete: return "incomplete";
    case RunStatus::kPartial: return "partial";
  }
  return "?";
}

std::string summary_line(const SummaryRow& r) {
  const auto& t = r.totals;
  return fmt::format("{},{:.0f},{},{},{},{},{},{},{},{:.4f},{:.4f},{},{},{},{},{},{},{}", r.scenario, r.range_m,
                     r.algorithm, r.horizon, t.steps, t.star_connected_steps, t.graph_connected_steps,
                     t.star_feasible_steps, t.graph_feasible_steps, t.plan_ms_median, t.plan_ms_max,
                     t.incomplete_steps, t.outages, t.regained_outages, t.reconnect_steps, t.plans_missed, to_string(r.status),
                     kTraceSchemaVersion);
}

std::string outage_line(const SummaryRow& r, const Outage& o) {
  return fmt::format("{},{:.0f},{},{},{},{},{},{}", r.scenario, r.range_m, r.algorithm, r.horizon, o.first_step, o.steps,
                     o.regained ? 1 : 0, o.feasible_steps);
}

std::string run_key(const std::string& line) {
  std::size_t at = 0;
  for (int field = 0; field < 4 && at != std::string::npos; ++field) {
    at = line.find(',', field == 0 ? 0 : at + 1);
  }
  return at == std::string::npos ? line : line.substr(0, at);
}

std::optional<SummaryRow> parse_summary_line(const std::string& line) {
  std::vector<std::string> v;
  std::stringstream ls(line);
  for (std::string x; std::getline(ls, x, ',');) v.push_back(x);
  if (v.size() != 18) return std::nullopt;
  try {
    SummaryRow r;
    r.scenario = v[0];
    r.range_m = std::stod(v[1]);
    r.algorithm = v[2];
    r.horizon = std::stoi(v[3]);
    r.totals.steps = std::stol(v[4]);
    r.totals.star_connected_steps = std::stol(v[5]);
    r.totals.graph_connected_steps = std::stol(v[6]);
    r.totals.star_feasible_steps = std::stol(v[7]);
    r.totals.graph_feasible_steps = std::stol(v[8]);
    r.totals.plan_ms_median = std::stod(v[9]);
    r.totals.plan_ms_max = std::stod(v[10]);
    r.totals.incomplete_steps = std::stol(v[11]);
    r.totals.outages = std::stol(v[12]);
    r.totals.regained_outages = std::stol(v[13]);
    r.totals.reconnect_steps = std::stol(v[14]);
    r.totals.plans_missed = std::stol(v[15]);
    if (v[16] == "complete") r.status = RunStatus::kComplete;
    else if (v[16] == "incomplete") r.status = RunStatus::kIncomplete;
    else if (v[16] == "partial") r.status = RunStatus::kPartial;
    else return std::nullopt;
    if (std::stoi(v[17]) != kTraceSchemaVersion) return std::nullopt;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string trace_name(const SummaryRow& r, std::string_view radio) {
  if (radio != "ideal") {
    return fmt::format("{}_{:g}_{}_F{}_{}.csv", r.scenario, r.range_m / 1000.0, r.algorithm, r.horizon, radio);
  }
  return fmt::format("{}_{:g}_{}_F{}.csv", r.scenario, r.range_m / 1000.0, r.algorithm, r.horizon);
}

std::string trace_tag(std::string_view radio, int relays, Coordination coordination) {
  if (relays <= 1) return std::string(radio);
  const std::string k = fmt::format("K{}{}", relays, coordination == Coordination::kJoint ? "-joint" : "");
  return radio == "ideal" ? k : fmt::format("{}_{}", radio, k);
}

std::string trace_header(std::size_t trackers, std::size_t relays, bool late) {
  std::string line = "step,t_s,relay_x_m,relay_y_m,relay_heading_rad,relay_speed_mps";
  if (relays > 1) {
    line += ",relay_alive";
    for (std::size_t k = 2; k <= relays; ++k) {
      line += fmt::format(",relay{0}_x_m,relay{0}_y_m,relay{0}_heading_rad,relay{0}_speed_mps,relay{0}_alive", k);
    }
  }
  for (std::size_t i = 1; i <= trackers; ++i) {
    line += fmt::format(",tracker{0}_x_m,tracker{0}_y_m,est{0}_x_m,est{0}_y_m", i);
  }
  line += ",star_connected,graph_connected,star_feasible,graph_feasible";
  for (std::size_t i = 1; i <= trackers; ++i) line += fmt::format(",tracker{0}_heard,tracker{0}_age_s", i);
  if (relays > 1) {  // (v3) what every relay heard
    for (std::size_t k = 1; k <= relays; ++k) {
      for (std::size_t i = 1; i <= trackers; ++i) line += fmt::format(",relay{0}_tracker{1}_heard,relay{0}_tracker{1}_age_s", k, i);
    }
  }
  if (late) {  // (v4, real time) telemetry due at the step that came after the relay fused it
    for (std::size_t i = 1; i <= trackers; ++i) line += fmt::format(",tracker{}_late", i);
    if (relays > 1) {
      for (std::size_t k = 1; k <= relays; ++k) {
        for (std::size_t i = 1; i <= trackers; ++i) line += fmt::format(",relay{}_tracker{}_late", k, i);
      }
    }
  }
  line += ",complete,missing";
  return line;
}

void write_trace_header(std::ostream& out, std::size_t trackers, std::size_t relays, bool late) {
  out << trace_header(trackers, relays, late) << "\n";
}

void write_trace_row(std::ostream& out, const TraceRow& r) {
  std::string line = fmt::format("{},{:g},{:.3f},{:.3f},{:.6f},{:g}", r.step, r.t_s, r.relay.position_m.x(),
                                 r.relay.position_m.y(), r.relay.heading_rad, r.relay.speed_mps);
  if (r.relays.size() > 1) {
    line += fmt::format(",{:d}", r.relay_alive.at(0) ? 1 : 0);
    for (std::size_t k = 1; k < r.relays.size(); ++k) {
      const auto& q = r.relays[k];
      line += fmt::format(",{:.3f},{:.3f},{:.6f},{:g},{:d}", q.position_m.x(), q.position_m.y(), q.heading_rad, q.speed_mps,
                          r.relay_alive.at(k) ? 1 : 0);
    }
  }
  for (std::size_t i = 0; i < r.truth_m.size(); ++i) {
    line += fmt::format(",{:.3f},{:.3f},{:.3f},{:.3f}", r.truth_m[i].x(), r.truth_m[i].y(), r.estimate_m[i].x(),
                        r.estimate_m[i].y());
  }
  line += fmt::format(",{:d},{:d},{:d},{:d}", r.score.star_connected ? 1 : 0, r.score.graph_connected ? 1 : 0,
                      r.score.star_feasible ? 1 : 0, r.score.graph_feasible ? 1 : 0);
  for (std::size_t i = 0; i < r.truth_m.size(); ++i) {
    const bool heard = i < r.heard.size() && r.heard[i];
    const double age = i < r.sample_age_s.size() ? r.sample_age_s[i] : std::numeric_limits<double>::quiet_NaN();
    line += fmt::format(",{:d},{:g}", heard ? 1 : 0, age);  // nan: nothing fused yet
  }
  if (r.relays.size() > 1) {
    for (std::size_t k = 0; k < r.relays.size(); ++k) {
      for (std::size_t i = 0; i < r.truth_m.size(); ++i) {
        const bool heard = k < r.relay_heard.size() && i < r.relay_heard[k].size() && r.relay_heard[k][i];
        const double age = k < r.relay_age_s.size() && i < r.relay_age_s[k].size() ? r.relay_age_s[k][i]
                                                                                   : std::numeric_limits<double>::quiet_NaN();
        line += fmt::format(",{:d},{:g}", heard ? 1 : 0, age);
      }
    }
  }
  if (!r.late.empty()) {
    for (std::size_t i = 0; i < r.truth_m.size(); ++i) line += fmt::format(",{:d}", i < r.late.size() && r.late[i] ? 1 : 0);
    for (const auto& per : r.relay_late) {
      for (std::size_t i = 0; i < r.truth_m.size(); ++i) line += fmt::format(",{:d}", i < per.size() && per[i] ? 1 : 0);
    }
  }
  std::string missing;
  for (const auto& m : r.missing) missing += (missing.empty() ? "" : ";") + m;
  line += fmt::format(",{:d},{}\n", r.missing.empty() ? 1 : 0, missing.empty() ? "none" : missing);
  out << line;
}

void write_trace(std::ostream& out, const RunResult& run, std::size_t trackers) {
  write_trace_header(out, trackers, run.rows.empty() ? 1 : std::max<std::size_t>(1, run.rows.front().relays.size()));
  for (const auto& r : run.rows) write_trace_row(out, r);
}

namespace {

struct Cell {
  double graph_min = 0.0, star_min = 0.0, relative = 0.0;
  int n = 0;
};

double ratio(long a, long b) { return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 1.0; }

}  // namespace

std::string table_markdown(const std::vector<SummaryRow>& rows, double step_s, const std::string& preset) {
  std::set<double> ranges;
  std::set<int> horizons;
  std::vector<std::string> algorithms;  // in the enum's order, then unknown ones
  for (const auto& name : algorithm_names()) {
    if (std::any_of(rows.begin(), rows.end(), [&](const SummaryRow& r) { return r.algorithm == name; })) {
      algorithms.push_back(name);
    }
  }
  std::set<std::string> scenarios;
  for (const auto& r : rows) {
    ranges.insert(r.range_m);
    horizons.insert(r.horizon);
    scenarios.insert(r.scenario);
  }
  // Mean over scenarios of each (range, algorithm, horizon).
  std::map<std::tuple<double, std::string, int>, Cell> cells;
  for (const auto& r : rows) {
    Cell& c = cells[{r.range_m, r.algorithm, r.horizon}];
    const auto& t = r.totals;
    c.graph_min += static_cast<double>(t.graph_connected_steps) * step_s / 60.0;
    c.star_min += static_cast<double>(t.star_connected_steps) * step_s / 60.0;
    const auto alg = parse_algorithm(r.algorithm);
    c.relative += alg && scored_single_hop(*alg) ? ratio(t.star_connected_steps, t.star_feasible_steps)
                                                      : ratio(t.graph_connected_steps, t.graph_feasible_steps);
    ++c.n;
  }
  for (auto& [k, c] : cells) {
    c.graph_min /= c.n;
    c.star_min /= c.n;
    c.relative /= c.n;
  }
  std::string md = fmt::format(
      "# Connected time per algorithm (information model: {})\n\n"
      "Means over {} scenario(s). *Connected* = the disk graph of relay and trackers is connected "
      "(multi-hop); *star* = every tracker within range of the relay (single-hop). Improvement is over "
      "the centre-of-mass baseline at the same horizon. Relative connectivity = connected / feasible "
      "time (single-hop against the single-hop bound, every other algorithm against the multi-hop "
      "bound).\n",
      preset, scenarios.size());
  for (double range : ranges) {
    md += fmt::format("\n## R = {:g} km\n\n| algorithm |", range / 1000.0);
    for (int h : horizons) md += fmt::format(" connected min F={0} | vs baseline F={0} | star min F={0} | relative F={0} |", h);
    md += "\n|---|";
    for (std::size_t i = 0; i < horizons.size(); ++i) md += "---:|---:|---:|---:|";
    md += "\n";
    for (const auto& a : algorithms) {
      md += "| " + a + " |";
      for (int h : horizons) {
        const auto it = cells.find({range, a, h});
        if (it == cells.end()) {
          md += " | | | |";
          continue;
        }
        const auto base = cells.find({range, "center-of-mass", h});
        std::string vs = "";
        if (base != cells.end() && base->second.graph_min > 0.0) {
          vs = fmt::format("{:+.1f} %", 100.0 * (it->second.graph_min / base->second.graph_min - 1.0));
        }
        md += fmt::format(" {:.1f} | {} | {:.1f} | {:.1f} % |", it->second.graph_min, vs, it->second.star_min,
                          100.0 * it->second.relative);
      }
      md += "\n";
    }
    // The bound depends on the trajectory and range only: average it over scenarios.
    std::map<std::string, std::pair<long, long>> feasible;  // scenario -> (graph, star)
    for (const auto& r : rows) {
      if (r.range_m == range) feasible[r.scenario] = {r.totals.graph_feasible_steps, r.totals.star_feasible_steps};
    }
    double g = 0.0, st = 0.0;
    for (const auto& [sc, f] : feasible) {
      g += static_cast<double>(f.first) * step_s / 60.0;
      st += static_cast<double>(f.second) * step_s / 60.0;
    }
    const auto n = static_cast<double>(std::max<std::size_t>(1, feasible.size()));
    md += fmt::format("\nMaximum lifetime (Section VI bound): multi-hop {:.1f} min, single-hop {:.1f} min.\n",
                      g / n, st / n);
  }
  return md;
}

}  // namespace uavrelay::sim
