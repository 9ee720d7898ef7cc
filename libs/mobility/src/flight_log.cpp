#include "uavrelay/mobility/flight_log.hpp"

#include "uavrelay/core/format.hpp"

// fast-cpp-csv-parser (Debian libfccp-dev) lives in /usr/include, so its own
// warnings are not silenced as a system header; keep them out of -Werror here.
#define CSV_IO_NO_THREAD
#pragma GCC diagnostic push
#ifdef __clang__
#pragma clang diagnostic ignored "-Wunknown-warning-option"  // the fuzz build (clang)
#endif
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <libfccp/csv.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

namespace uavrelay::mobility {
namespace {

struct Sample {
  double t_s;
  Vec2 p;
  Vec2 v;
  int line;
};

constexpr const char* kColumns[] = {"t_s", "id", "x_m", "y_m", "vx_mps", "vy_mps"};

[[noreturn]] void fail(const std::string& path, int line, int column, const std::string& what) {
  std::string where = path;
  if (line > 0) where += ":" + std::to_string(line) + ":" + std::to_string(std::max(column, 1));
  throw FlightLogError(where + ": " + what);
}

// A number as people write it (6 significant digits: 1414.21, 1e+12).
std::string num(double x) { return format_number(x); }

int column_number(const std::vector<std::string>& header, const char* name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? 0 : static_cast<int>(it - header.begin()) + 1;
}

// Linear interpolation of a tracker's samples at time t (t within its span).
Vec2 lerp_at(const std::vector<Sample>& s, double t, bool velocity, bool have_velocity) {
  auto hi = std::upper_bound(s.begin(), s.end(), t,
                             [](double x, const Sample& a) { return x < a.t_s; });
  if (hi == s.begin()) hi = std::next(hi);
  if (hi == s.end()) hi = std::prev(s.end());
  const Sample& b = *hi;
  const Sample& a = *std::prev(hi);
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  if (!velocity) return a.p + w * (b.p - a.p);
  if (have_velocity) return a.v + w * (b.v - a.v);
  return (b.p - a.p) / (b.t_s - a.t_s);
}

using LogReader = io::CSVReader<6, io::trim_chars<' ', '\t'>, io::no_quote_escape<','>, io::throw_on_overflow,
                               io::single_line_comment<'#'>>;

// `make_reader()` opens the log (a file or a buffer), `raw` is the same bytes as a
// stream (for the header line only); `path` names it in messages.
template <class MakeReader>
Trajectory read_log(const std::string& path, const MakeReader& make_reader, std::istream& raw, double step_s,
                    const FlightLogLimits& limits) {
  if (!(step_s > 0.0)) throw FlightLogError(path + ": step_s must be > 0");
  std::map<UavId, std::vector<Sample>> by_id;
  std::vector<std::string> header;
  bool have_velocity = false;
  std::size_t samples = 0;
  try {
    std::unique_ptr<LogReader> reader = make_reader();
    LogReader& in = *reader;
    in.read_header(io::ignore_missing_column, kColumns[0], kColumns[1], kColumns[2], kColumns[3],
                   kColumns[4], kColumns[5]);
    // fast-cpp-csv-parser keeps the file's column order private; read the header
    // line once more (only that line) for its line number and the field numbers
    // that error messages give.
    int header_line = 0;
    {
      std::string first;
      while (std::getline(raw, first)) {
        ++header_line;
        if (!first.empty() && first[0] != '#') break;
      }
      std::string cell;
      for (char ch : first + ",") {
        if (ch == ',') {
          cell.erase(0, cell.find_first_not_of(" \t\r"));
          cell.erase(cell.find_last_not_of(" \t\r") + 1);
          header.push_back(cell);
          cell.clear();
        } else {
          cell += ch;
        }
      }
    }
    for (const char* required : {"t_s", "id", "x_m", "y_m"}) {
      if (!in.has_column(required)) {
        fail(path, header_line, 1, std::string("missing column '") + required + "'");
      }
    }
    const bool vx = in.has_column("vx_mps");
    const bool vy = in.has_column("vy_mps");
    if (vx != vy) fail(path, header_line, 1, "vx_mps and vy_mps must be given together");
    have_velocity = vx;
    double t = 0, x = 0, y = 0, vxv = 0, vyv = 0;
    long long id = 0;
    while (in.read_row(t, id, x, y, vxv, vyv)) {
      const int line = static_cast<int>(in.get_file_line());
      const std::pair<const char*, double> fields[] = {
          {"t_s", t}, {"x_m", x}, {"y_m", y}, {"vx_mps", vxv}, {"vy_mps", vyv}};
      for (const auto& [name, value] : fields) {
        if (!std::isfinite(value)) {
          fail(path, line, column_number(header, name), std::string("non-finite ") + name);
        }
      }
      if (id < 0 || id > 0xFFFFFFFFLL) {
        fail(path, line, column_number(header, "id"), "id must be in [0, 2^32)");
      }
      if (!by_id.contains(static_cast<UavId>(id)) && by_id.size() >= limits.max_trackers) {
        fail(path, line, column_number(header, "id"), "more than " + std::to_string(limits.max_trackers) + " trackers");
      }
      if (have_velocity && std::hypot(vxv, vyv) > limits.max_speed_mps) {
        fail(path, line, column_number(header, "vx_mps"),
             "|velocity| = " + num(std::hypot(vxv, vyv)) + " m/s is more than " + num(limits.max_speed_mps) + " m/s" +
                 limits.max_speed_note);
      }
      auto& v = by_id[static_cast<UavId>(id)];
      if (!v.empty() && !(t > v.back().t_s)) {
        fail(path, line, column_number(header, "t_s"),
             "t_s of id " + std::to_string(id) + " must increase (previous sample at line " +
                 std::to_string(v.back().line) + ")");
      }
      if (!v.empty()) {
        const double speed = (Vec2(x, y) - v.back().p).norm() / (t - v.back().t_s);
        if (speed > limits.max_speed_mps) {
          fail(path, line, column_number(header, "x_m"),
               "id " + std::to_string(id) + " moves at " + num(speed) + " m/s since line " +
                   std::to_string(v.back().line) + ", more than " + num(limits.max_speed_mps) + " m/s" + limits.max_speed_note);
        }
      }
      if (++samples > limits.max_samples) {
        fail(path, line, 1, "more than " + std::to_string(limits.max_samples) + " samples");
      }
      v.push_back({t, Vec2(x, y), Vec2(vxv, vyv), line});
    }
  } catch (const io::error::base& e) {
    int line = 0;
    if (const auto* wl = dynamic_cast<const io::error::with_file_line*>(&e)) line = wl->file_line;
    int column = 1;
    if (const auto* wc = dynamic_cast<const io::error::with_column_name*>(&e)) {
      column = std::max(1, column_number(header, wc->column_name));
    }
    // fast-cpp-csv-parser calls every number "integer"; say what was wrong instead.
    if (const auto* nd = dynamic_cast<const io::error::no_digit*>(&e)) {
      fail(path, line, column, std::string(nd->column_name) + ": '" + nd->column_content + "' is not a number");
    }
    fail(path, line, column, e.what());
  }
  if (by_id.empty()) throw FlightLogError(path + ": no samples");
  double t0 = -INFINITY;
  double t1 = INFINITY;
  for (const auto& [id, s] : by_id) {
    if (s.size() < 2) {
      fail(path, s.front().line, 1, "tracker " + std::to_string(id) + " has fewer than 2 samples");
    }
    t0 = std::max(t0, s.front().t_s);
    t1 = std::min(t1, s.back().t_s);
  }
  if (t1 < t0) throw FlightLogError(path + ": the trackers' time spans do not overlap");
  const double grid = std::floor((t1 - t0) / step_s + 1e-9) + 1.0;
  if (grid > static_cast<double>(limits.max_steps)) {
    throw FlightLogError(path + ": the common time span (" + num(t1 - t0) + " s) is " + num(grid) + " steps of " +
                         num(step_s) + " s, more than " + std::to_string(limits.max_steps));
  }
  const double states = grid * static_cast<double>(by_id.size());
  if (states > static_cast<double>(limits.max_states)) {
    throw FlightLogError(path + ": " + std::to_string(static_cast<long long>(grid)) + " steps of " +
                         std::to_string(by_id.size()) + " trackers are more than " +
                         std::to_string(limits.max_states) + " tracker states");
  }
  const auto steps = static_cast<std::size_t>(grid);

  Trajectory traj;
  traj.name = path;
  traj.step_s = step_s;
  for (const auto& [id, s] : by_id) traj.ids.push_back(id);
  traj.states.assign(steps, std::vector<TrackerState>(traj.ids.size()));
  std::size_t i = 0;
  for (const auto& [id, s] : by_id) {
    for (std::size_t k = 0; k < steps; ++k) {
      const double t = std::min(t0 + static_cast<double>(k) * step_s, t1);
      traj.states[k][i].position_m = lerp_at(s, t, false, have_velocity);
      traj.states[k][i].velocity_mps = lerp_at(s, t, true, have_velocity);
    }
    for (std::size_t k = 0; k + 1 < steps; ++k) {
      traj.states[k][i].accel_mps2 =
          (traj.states[k + 1][i].velocity_mps - traj.states[k][i].velocity_mps) / step_s;
    }
    ++i;
  }
  return traj;
}

}  // namespace

Trajectory load_flight_log(const std::string& path, double step_s, const FlightLogLimits& limits) {
  std::error_code ec;  // (the throwing overload throws for a name too long: found by fuzz_config)
  if (std::filesystem::is_directory(path, ec)) throw FlightLogError(path + ": is a directory, not a flight log");
  std::ifstream raw(path);
  if (!raw) throw FlightLogError(path + ": cannot open");
  return read_log(path, [&] { return std::make_unique<LogReader>(path); }, raw, step_s, limits);
}

Trajectory parse_flight_log(std::string_view text, const std::string& name, double step_s,
                            const FlightLogLimits& limits) {
  std::istringstream raw{std::string(text)};
  return read_log(
      name, [&] { return std::make_unique<LogReader>(name, text.data(), text.data() + text.size()); }, raw,
      step_s, limits);
}

}  // namespace uavrelay::mobility
