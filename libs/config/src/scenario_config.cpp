#include "uavrelay/config/scenario_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/core/format.hpp"
#include "uavrelay/mobility/flight_log.hpp"
#include "uavrelay/network/connectivity.hpp"
#include "uavrelay/sim/algorithm.hpp"
#include "yaml_reader.hpp"

namespace uavrelay::config {
namespace {

using detail::MapReader;
using detail::Node;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kRadioStream = 0x7261646f;  // "rado": the radio's draws, apart from sensor noise

double positive(const Node& n, bool allow_zero = false) {
  const double v = n.as_double();
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
    n.fail(allow_zero ? "must be >= 0" : "must be > 0");
  }
  return v;
}

double finite(const Node& n) {
  const double v = n.as_double();
  if (!std::isfinite(v)) n.fail("must be finite");
  return v;
}

int int_at_least(const Node& n, long long min) {
  const long long v = n.as_int();
  if (v < min) n.fail("must be >= " + std::to_string(min));
  if (v > 1000000000LL) n.fail("is too large");
  return static_cast<int>(v);
}

// n as an integer in [min, max] (config::limits).
int int_in(const Node& n, long long min, long long max) {
  const long long v = n.as_int();
  if (v < min || v > max) n.fail("must be within " + std::to_string(min) + ".." + std::to_string(max));
  return static_cast<int>(v);
}

// A positive number at most `max` (`unit` names it in the message).
double positive_at_most(const Node& n, double max, const std::string& unit) {
  const double v = positive(n);
  if (v > max) {
    n.fail("must be <= " + format_number(max) + (unit.empty() ? "" : " " + unit));
  }
  return v;
}

// A finite number within [-max_abs, max_abs] (`unit` names it in the message).
double within(const Node& n, double max_abs, const std::string& unit) {
  const double v = finite(n);
  if (std::abs(v) > max_abs) n.fail("must be within +-" + format_number(max_abs) + (unit.empty() ? "" : " " + unit));
  return v;
}

// A number in [min, max] (`unit` names it in the message).
double number_in(const Node& n, double min, double max, const std::string& unit) {
  const double v = finite(n);
  if (v < min || v > max) {
    n.fail("must be within [" + format_number(min) + ", " + format_number(max) + "]" + (unit.empty() ? "" : " " + unit));
  }
  return v;
}

// A seed: any integer >= 0 that yaml-cpp reads as a 64-bit signed one.
std::uint64_t seed_at(const Node& n) {
  const long long v = n.as_int();
  if (v < 0) n.fail("must be >= 0");
  return static_cast<std::uint64_t>(v);
}

// A heading in degrees, |h| <= 360 (as radians).
double heading_deg(const Node& n) { return within(n, limits::kMaxHeadingDeg, "deg") * kDeg; }

// Set-like lists: the element repeating an earlier one is an error at its place.
template <class T>
void no_repeats(const Node& list, const std::vector<T>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (values[i] == values[j]) list.elements()[i].fail("repeats element [" + std::to_string(j) + "]");
    }
  }
}

// A set of turns per step, each within (-180, 180) deg.
std::vector<double> turns_deg(const Node& n) {
  std::vector<double> out;
  const auto items = n.elements();
  if (items.empty()) n.fail("must not be empty");
  for (const Node& e : items) {
    const double v = finite(e);
    if (std::abs(v) >= 180.0) e.fail("a turn must be within (-180, 180) deg");
    out.push_back(v * kDeg);
  }
  return out;
}

std::vector<double> positives(const Node& n) {
  std::vector<double> out;
  const auto items = n.elements();
  if (items.empty()) n.fail("must not be empty");
  for (const Node& e : items) out.push_back(positive_at_most(e, limits::kMaxSpeedMps, "m/s"));
  return out;
}

// network.radio (libs/radio: the model and its parameters; R is the run's range).
void read_radio(const Node& n, ScenarioConfig& c) {
  radio::RadioSettings& r = c.radio;
  MapReader m(n);
  if (auto v = m.at("model"); v.defined()) {
    const std::string name = v.as_string();
    const auto kind = radio::parse_radio_kind(name);
    if (!kind) v.fail("must be one of ideal, disk, fading; got '" + name + "'");
    r.kind = *kind;
  }
  if (auto v = m.at("link_loss"); v.defined()) {
    r.link_loss = positive(v, true);
    if (r.link_loss >= 1.0) v.fail("must be in [0, 1)");
  }
  if (auto v = m.at("per_hop_delay_steps"); v.defined()) r.per_hop_delay_steps = int_in(v, 0, limits::kMaxHopDelaySteps);
  if (auto v = m.at("path_loss_exponent"); v.defined()) r.path_loss_exponent = positive_at_most(v, 10.0, "");
  if (auto v = m.at("shadowing_sigma_db"); v.defined()) r.shadowing_sigma_db = positive_at_most(v, 100.0, "dB");
  m.done();
}

void read_noise(Node n, estimation::NoiseSettings& noise) {
  MapReader m(n);
  if (auto v = m.at("position_sigma_m"); v.defined()) noise.position_sigma_m = number_in(v, 0.0, limits::kMaxDistanceM, "m");
  if (auto v = m.at("velocity_sigma_mps"); v.defined()) noise.velocity_sigma_mps = number_in(v, 0.0, limits::kMaxSpeedMps, "m/s");
  if (auto v = m.at("accel_sigma_mps2"); v.defined()) noise.accel_sigma_mps2 = number_in(v, 0.0, limits::kMaxAccelMps2, "m/s^2");
  m.done();
}

// A generated tracker's speed, checked against scenario.max_tracker_speed_mps once
// every section is read (the check needs the sensor noise too).
struct SpeedAt {
  Node at;
  double speed_mps;
};

mobility::TrackerSpec read_tracker(const Node& n, std::vector<SpeedAt>& speeds) {
  MapReader m(n);
  mobility::TrackerSpec t;
  const Node id = m.required("id");
  const long long idv = id.as_int();
  if (idv < 0 || idv > 0xFFFFFFFFLL) id.fail("must be in [0, 2^32)");
  t.id = static_cast<mobility::UavId>(idv);
  const Node start = m.required("start_m");
  const auto xy = start.as_doubles();
  if (xy.size() != 2 || !std::isfinite(xy[0]) || !std::isfinite(xy[1])) start.fail("expected [x_m, y_m]");
  if (std::abs(xy[0]) > limits::kMaxDistanceM || std::abs(xy[1]) > limits::kMaxDistanceM) {
    start.fail("must be within +-" + format_number(limits::kMaxDistanceM) + " m of the origin");
  }
  t.start_m = mobility::Vec2(xy[0], xy[1]);
  t.heading_rad = heading_deg(m.required("heading_deg"));
  const Node speed = m.required("speed_mps");
  t.speed_mps = number_in(speed, 0.0, limits::kMaxSpeedMps, "m/s");
  speeds.push_back({speed, t.speed_mps});
  t.turn_set_rad = {-15.0 * kDeg, 0.0, 15.0 * kDeg};
  if (auto v = m.at("turn_set_deg"); v.defined()) t.turn_set_rad = turns_deg(v);
  m.done();
  return t;
}

// The whole flight log of a config, within config::limits.
mobility::Trajectory flight_log_trajectory(const ScenarioConfig& c) {
  mobility::FlightLogLimits lim;
  lim.max_speed_mps = c.max_tracker_speed_mps;
  lim.max_speed_note = fmt::format(" (scenario.max_tracker_speed_mps, {}: the relay's filter bank refuses faster telemetry;"
                                   " raise it, up to {}, for faster aircraft)",
                                   c.max_tracker_speed_mps == estimation::FilterBankSettings{}.max_speed_mps ? "default" : "set",
                                   limits::kMaxSpeedMps);
  lim.max_trackers = static_cast<std::size_t>(limits::kMaxTrackers);
  lim.max_steps = static_cast<std::size_t>(limits::kMaxSteps);
  lim.max_samples = static_cast<std::size_t>(limits::kMaxTrackerStates);
  lim.max_states = static_cast<std::size_t>(limits::kMaxTrackerStates);
  return mobility::load_flight_log(c.flight_log_path, c.step_s, lim);
}

bool loaded_matches(const ScenarioConfig& c) {
  const auto& l = c.loaded_flight_log;
  return l.trajectory && l.path == c.flight_log_path && l.step_s == c.step_s;
}

// The flight log of a config, read once per path and step (ScenarioConfig::loaded_flight_log).
const mobility::Trajectory& flight_log_once(ScenarioConfig& c) {
  if (!loaded_matches(c)) {
    c.loaded_flight_log = {c.flight_log_path, c.step_s,
                           std::make_shared<const mobility::Trajectory>(flight_log_trajectory(c))};
  }
  return *c.loaded_flight_log.trajectory;
}

// A flight log's steps bound `steps` (a run cannot fly past its data): a `steps` key
// beyond them is an error at that key; fewer steps truncate (build_trajectories).
void check_steps_within_log(const Node& steps_key, ScenarioConfig& c) {
  if (c.source != TrajectorySource::kFlightLog || c.flight_log_path.empty()) return;
  std::size_t have = 0;
  try {
    have = flight_log_once(c).steps();
  } catch (const mobility::FlightLogError&) {
    return;  // reported, located in the log, when the log is loaded for the run
  }
  if (static_cast<std::size_t>(c.steps) > have) {
    steps_key.fail("is " + std::to_string(c.steps) + " but the flight log " + c.flight_log_path + " has only " +
                   std::to_string(have) + " steps of " + format_number(c.step_s) + " s");
  }
}

// Trackers of every trajectory of a config when the loader can tell (a flight log
// that does not load is reported when the run loads it).
std::optional<std::size_t> trackers_at_load(ScenarioConfig& c) {
  switch (c.source) {
    case TrajectorySource::kPublished: return std::nullopt;  // three, always within every limit
    case TrajectorySource::kFleet: return c.trackers.size();
    case TrajectorySource::kRandom: return static_cast<std::size_t>(c.random.trackers);
    case TrajectorySource::kFlightLog:
      try {
        return flight_log_once(c).ids.size();
      } catch (const mobility::FlightLogError&) {
        return std::nullopt;
      }
  }
  return std::nullopt;
}

// Every algorithm fits the scenario's tracker count; else a located error at `where`
// (the algorithm's node, or the section when the algorithms are the defaults).
void check_algorithms_fit(ScenarioConfig& c, const std::vector<sim::Algorithm>& algorithms,
                          const std::vector<Node>& where) {
  const auto n = trackers_at_load(c);
  if (!n) return;
  for (std::size_t i = 0; i < algorithms.size(); ++i) {
    if (const auto why = algorithm_fits(algorithms[i], *n, c.relays)) where[std::min(i, where.size() - 1)].fail(*why);
  }
}

void read_scenario_section(MapReader& top, ScenarioConfig& c, std::vector<SpeedAt>& speeds) {
  MapReader s(top.at("scenario"));
  if (auto v = s.at("source"); v.defined()) {
    const std::string src = v.as_string();
    if (src == "published") c.source = TrajectorySource::kPublished;
    else if (src == "fleet") c.source = TrajectorySource::kFleet;
    else if (src == "random") c.source = TrajectorySource::kRandom;
    else if (src == "flight_log") c.source = TrajectorySource::kFlightLog;
    else v.fail("must be one of published, fleet, random, flight_log; got '" + src + "'");
  }
  if (auto v = s.at("published"); v.defined()) {
    if (v.is_scalar() && v.as_string() == "all") {
      // keep the default 1..20
    } else {
      c.published.clear();
      for (const Node& e : v.elements()) {
        const long long k = e.as_int();
        if (k < 1 || k > mobility::kPublishedScenarioCount) e.fail("published scenario ids are 1..20");
        c.published.push_back(static_cast<int>(k));
      }
      if (c.published.empty()) v.fail("must not be empty");
    }
  }
  if (auto v = s.at("seed"); v.defined()) c.seed = seed_at(v);
  if (auto v = s.at("step_s"); v.defined()) c.step_s = number_in(v, limits::kMinStepS, limits::kMaxStepS, "s");
  if (auto v = s.at("steps"); v.defined()) c.steps = int_in(v, 1, limits::kMaxSteps);
  if (auto v = s.at("turn_interval_steps"); v.defined()) c.turn_interval_steps = int_in(v, 1, limits::kMaxSteps);
  if (auto v = s.at("trackers"); v.defined()) {
    for (const Node& e : v.elements()) c.trackers.push_back(read_tracker(e, speeds));
    for (std::size_t i = 0; i < c.trackers.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (c.trackers[i].id == c.trackers[j].id) v.elements()[i].fail("duplicate tracker id");
      }
    }
    if (c.trackers.size() > static_cast<std::size_t>(limits::kMaxTrackers)) {
      v.fail("at most " + std::to_string(limits::kMaxTrackers) + " trackers");
    }
  }
  if (auto v = s.at("random"); v.defined()) {
    MapReader r(v);
    if (auto w = r.at("trackers"); w.defined()) c.random.trackers = int_in(w, 1, limits::kMaxTrackers);
    if (auto w = r.at("scenarios"); w.defined()) c.random_scenarios = int_in(w, 1, limits::kMaxRandomScenarios);
    if (auto w = r.at("start_radius_m"); w.defined()) c.random.start_radius_m = number_in(w, 0.0, limits::kMaxDistanceM, "m");
    if (auto w = r.at("speeds_mps"); w.defined()) {
      c.random.speeds_mps = positives(w);
      for (std::size_t i = 0; i < c.random.speeds_mps.size(); ++i) speeds.push_back({w.elements()[i], c.random.speeds_mps[i]});
    }
    if (auto w = r.at("turn_set_deg"); w.defined()) c.random.turn_set_rad = turns_deg(w);
    r.done();
  }
  if (auto v = s.at("max_tracker_speed_mps"); v.defined()) c.max_tracker_speed_mps = positive_at_most(v, limits::kMaxSpeedMps, "m/s");
  if (auto v = s.at("flight_log"); v.defined()) {
    std::filesystem::path p(v.as_string());
    if (p.is_relative() && !c.file.empty()) p = std::filesystem::path(c.file).parent_path() / p;
    c.flight_log_path = p.string();
  }
  // Cross-field checks, reported at the section.
  const Node section = s.node();
  if (c.source == TrajectorySource::kFleet && c.trackers.empty()) {
    (s.has("trackers") ? s.at("trackers") : section)
        .fail("source 'fleet' needs at least one tracker under scenario.trackers");
  }
  if (c.source == TrajectorySource::kFlightLog && c.flight_log_path.empty()) {
    section.fail("source 'flight_log' needs scenario.flight_log");
  }
  if (s.has("steps")) {
    c.steps_set = true;
    check_steps_within_log(s.at("steps"), c);
  }
  s.done();
}

// The joint reference plans exactly two relays; refused at the key that set K. (K
// relays fly any radio: radio::Radio::deliver_to_relays.)
void check_relays_fly(const Node& at, const ScenarioConfig& c) {
  if (c.coordination == sim::Coordination::kJoint && c.relays != 2) {
    at.fail("relay.coordination joint plans exactly two relays");
  }
}

// A generated tracker must not fly faster than the relay's filter bank believes: its
// measured speed (true speed plus the sensor's velocity noise, 5 sigma) would be refused
// as implausible. Checked after every section (the noise is under estimation).
void check_generated_speeds(const std::vector<SpeedAt>& speeds, const ScenarioConfig& c) {
  const double margin_mps = 5.0 * c.sensors.noise.velocity_sigma_mps;
  for (const SpeedAt& s : speeds) {
    if (s.speed_mps + margin_mps > c.max_tracker_speed_mps) {
      s.at.fail(fmt::format("{} m/s (plus 5 sigma of velocity noise, {} m/s) is faster than scenario.max_tracker_speed_mps, "
                            "{} m/s: the relay's filter bank would refuse this tracker's telemetry as implausible; raise "
                            "max_tracker_speed_mps (up to {})",
                            format_number(s.speed_mps), format_number(margin_mps), format_number(c.max_tracker_speed_mps),
                            limits::kMaxSpeedMps));
    }
  }
}

void read_common_sections(MapReader& top, ScenarioConfig& c) {
  std::vector<SpeedAt> speeds;
  read_scenario_section(top, c, speeds);
  {
    MapReader n(top.at("network"));
    if (auto v = n.at("ranges_km"); v.defined()) {
      c.ranges_m.clear();
      for (const Node& e : v.elements()) c.ranges_m.push_back(positive_at_most(e, limits::kMaxRangeKm, "km") * 1000.0);
      if (c.ranges_m.empty()) v.fail("must not be empty");
      no_repeats(v, c.ranges_m);
    }
    if (auto v = n.at("uncertainty_k_s"); v.defined()) c.uncertainty_k_s = number_in(v, 0.0, limits::kMaxDurationS, "s");
    if (auto v = n.at("radio"); v.defined()) read_radio(v, c);
    n.done();
  }
  {
    MapReader e(top.at("estimation"));
    if (auto v = e.at("sensor_noise"); v.defined()) read_noise(v, c.sensors.noise);
    if (auto v = e.at("filter_noise"); v.defined()) read_noise(v, c.filter.noise);
    if (auto v = e.at("process_noise"); v.defined()) {
      const std::string q = v.as_string();
      if (q == "discrete-white-acceleration") {
        c.filter.process_noise = estimation::ProcessNoise::kDiscreteWhiteAcceleration;
      } else if (q == "paper-eq6") {
        c.filter.process_noise = estimation::ProcessNoise::kPaperEq6Diagonal;
      } else {
        v.fail("must be discrete-white-acceleration or paper-eq6; got '" + q + "'");
      }
    }
    if (auto v = e.at("altitude_m"); v.defined()) c.sensors.altitude_m = within(v, limits::kMaxAltitudeM, "m");
    e.done();
  }
  {
    MapReader r(top.at("relay"));
    if (auto v = r.at("speeds_mps"); v.defined()) c.controls.speeds_mps = positives(v);
    if (auto v = r.at("turns_deg"); v.defined()) {
      c.controls.turns_rad = turns_deg(v);
    }
    if (auto v = r.at("start_heading_deg"); v.defined()) c.relay_start_heading_rad = heading_deg(v);
    if (auto v = r.at("bridge_lookahead_s"); v.defined()) c.bridge_lookahead_s = number_in(v, 0.0, limits::kMaxDurationS, "s");
    const Node count = r.at("count");
    if (count.defined()) {
      c.relays = int_in(count, 1, limits::kMaxRelays);
      check_relays_fly(count, c);
    }
    if (auto v = r.at("coordination"); v.defined()) {
      const std::string name = v.as_string();
      if (name == "sequential") c.coordination = sim::Coordination::kSequential;
      else if (name == "joint") c.coordination = sim::Coordination::kJoint;
      else v.fail("must be sequential or joint; got '" + name + "'");
      if (c.coordination == sim::Coordination::kJoint && c.relays != 2) {
        v.fail("joint plans exactly two relays (relay.count: 2): the centralised reference of 81^F sequences");
      }
      if (c.coordination == sim::Coordination::kJoint) {
        c.joint_mission_error = std::make_shared<const ConfigError>(v.error(
            "joint is the centralised reference, in process only (uavrelay-experiment): a mission's relays are separate "
            "processes, each planning for itself (sequential)"));
      }
    }
    r.done();
  }  check_generated_speeds(speeds, c);
}

Node load_root(const std::string& yaml, const std::string& file) {
  Node root = detail::parse_root(yaml, file);
  if (root.defined() && !root.is_map()) root.fail("the file must hold a map of sections");
  return root;
}

}  // namespace

ScenarioConfig parse_scenario(const std::string& yaml, const std::string& file) {
  ScenarioConfig c;
  c.file = file;
  Node root = load_root(yaml, file);
  MapReader top(root);
  read_common_sections(top, c);
  top.done();
  return c;
}

ScenarioConfig load_scenario(const std::string& path) {
  return parse_scenario(detail::read_file(path), path);
}

const std::vector<std::string>& known_algorithms() {
  return sim::algorithm_names();
}

namespace {
// `section.scenario_file` (relative to the file) or the inline scenario sections.
void read_scenario_source(MapReader& top, MapReader& section, const std::string& file, ScenarioConfig& out) {
  if (auto v = section.at("scenario_file"); v.defined()) {
    std::filesystem::path p(v.as_string());
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
    for (const char* name : {"scenario", "network", "estimation", "relay"}) {
      if (top.has(name)) {
        top.at(name).fail("give either " + section.node().key_path() + ".scenario_file or inline sections, not both");
      }
    }
    // Located at the key that names it (errors inside it are located in it).
    std::error_code ec;  // (the throwing overloads throw for a name too long: found by fuzz_config)
    if (std::filesystem::is_directory(p, ec)) v.fail("is a directory, not a scenario file: " + p.string());
    if (!std::filesystem::exists(p, ec)) v.fail(ec ? "cannot read " + p.string() + ": " + ec.message() : "no such file: " + p.string());
    out = load_scenario(p.string());
  } else {
    read_common_sections(top, out);
  }
}

sim::Algorithm algorithm_at(const Node& a) {
  const std::string name = a.as_string();
  const auto alg = sim::parse_algorithm(name);
  if (!alg) {
    std::string list;
    for (const auto& k : known_algorithms()) list += (list.empty() ? "" : ", ") + k;
    a.fail("unknown algorithm '" + name + "' (known: " + list + ")");
  }
  return *alg;
}
}  // namespace

std::optional<std::string> algorithm_fits(sim::Algorithm algorithm, std::size_t trackers, int relays) {
  const bool multi_hop = algorithm.info().multi_hop;
  static_assert(limits::kMaxTrackersMultiHop + 1 == network::kMaxReliabilityNodes);
  // Each relay plans on the trackers and the other relays (certain nodes): N + K - 1 "trackers".
  const std::size_t nodes = trackers + static_cast<std::size_t>(std::max(1, relays)) - 1;
  if (!multi_hop || nodes <= static_cast<std::size_t>(limits::kMaxTrackersMultiHop)) return std::nullopt;
  if (relays > 1) {
    return std::string(sim::to_string(algorithm)) + " plans on at most " + std::to_string(limits::kMaxTrackersMultiHop) +
           " other nodes (eq. 28's exact connectivity probability); " + std::to_string(trackers) + " trackers and " +
           std::to_string(relays - 1) + " other relays are " + std::to_string(nodes);
  }
  return std::string(sim::to_string(algorithm)) + " supports at most " + std::to_string(limits::kMaxTrackersMultiHop) +
         " trackers (eq. 28's exact connectivity probability); this scenario has " + std::to_string(trackers) +
         ": use single-hop or center-of-mass";
}

ExperimentConfig parse_experiment(const std::string& yaml, const std::string& file) {
  ExperimentConfig x;
  x.file = file;
  x.scenario.file = file;
  Node root = load_root(yaml, file);
  MapReader top(root);
  MapReader e(top.at("experiment"));
  read_scenario_source(top, e, file, x.scenario);
  if (auto v = e.at("algorithms"); v.defined()) {
    x.algorithms.clear();
    for (const Node& a : v.elements()) x.algorithms.push_back(algorithm_at(a));
    if (x.algorithms.empty()) v.fail("must not be empty");
    no_repeats(v, x.algorithms);
    check_algorithms_fit(x.scenario, x.algorithms, v.elements());
  } else {
    check_algorithms_fit(x.scenario, x.algorithms, {e.node()});
  }
  if (auto v = e.at("horizons"); v.defined()) {
    x.horizons.clear();
    for (const Node& h : v.elements()) x.horizons.push_back(int_in(h, 1, limits::kMaxHorizon));
    if (x.horizons.empty()) v.fail("must not be empty");
    no_repeats(v, x.horizons);
  }
  if (auto v = e.at("preset"); v.defined()) {
    const auto p = parse_preset(v.as_string());
    if (!p) v.fail("must be online or paper");
    x.preset = *p;
    if (x.preset == Preset::kPaper && x.scenario.relays > 1) v.fail("the paper preset flies one relay (relay.count: 1)");
  }
  if (auto v = e.at("jobs"); v.defined()) x.jobs = int_in(v, 1, limits::kMaxJobs);
  if (auto v = e.at("paper_estimate_runs"); v.defined()) x.paper_estimate_runs = int_in(v, 1, limits::kMaxEstimateRuns);
  if (auto v = e.at("seed"); v.defined()) x.seed = seed_at(v);
  e.done();
  top.done();
  return x;
}

ExperimentConfig load_experiment(const std::string& path) {
  return parse_experiment(detail::read_file(path), path);
}

namespace {
std::vector<Endpoint> endpoints_at(const Node& list, bool port_required) {
  std::vector<Endpoint> out;
  for (const Node& e : list.elements()) {
    Endpoint ep;
    if (auto why = parse_endpoint(e.as_string(), ep)) e.fail(*why);
    if (ep.port == 0 && port_required) ep.port = kDefaultDiscoveryServerPort;
    out.push_back(ep);
  }
  if (out.empty()) list.fail("must list at least one ADDR[:PORT]");
  return out;
}

// mission.discovery (multicast | server | peers), mission.discovery_servers, mission.peers.
void read_discovery(MapReader& s, Discovery& d) {
  const Node mode = s.at("discovery");
  const Node servers = s.at("discovery_servers");
  const Node peers = s.at("peers");
  if (mode.defined()) {
    const std::string m = mode.as_string();
    if (m == "multicast") {
      d.mode = DiscoveryMode::kMulticast;
    } else if (m == "server") {
      d.mode = DiscoveryMode::kServer;
    } else if (m == "peers") {
      d.mode = DiscoveryMode::kPeers;
    } else {
      mode.fail("must be multicast, server or peers; got '" + m + "'");
    }
  }
  if (servers.defined()) d.servers = endpoints_at(servers, true);
  if (peers.defined()) d.peers = endpoints_at(peers, false);
  if (d.mode == DiscoveryMode::kServer && d.servers.empty()) {
    mode.fail("server discovery needs mission.discovery_servers (e.g. [\"10.0.0.1:11811\"])");
  }
  if (d.mode == DiscoveryMode::kPeers && d.peers.empty()) mode.fail("peers discovery needs mission.peers");
  if (d.mode != DiscoveryMode::kServer && servers.defined()) servers.fail("only used with discovery: server");
  if (d.mode != DiscoveryMode::kPeers && peers.defined()) peers.fail("only used with discovery: peers");
}
}  // namespace

std::optional<std::string> parse_endpoint(const std::string& text, Endpoint& out) {
  const auto colon = text.rfind(':');
  const std::string host = text.substr(0, colon);
  const auto is_digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  bool ok = !host.empty();
  if (ok && std::all_of(host.begin(), host.end(), [&](char c) { return is_digit(c) || c == '.'; })) {
    // Dotted IPv4: four decimal octets 0..255.
    int octets = 0;
    std::size_t i = 0;
    while (ok && i <= host.size()) {
      std::size_t j = i;
      while (j < host.size() && is_digit(host[j])) ++j;
      ok = j > i && j - i <= 3 && std::stoi(host.substr(i, j - i)) <= 255;
      ++octets;
      i = j + 1;
    }
    ok = ok && octets == 4;
  } else if (ok) {
    // A host name (RFC 1123): dot-separated labels of letters, digits and '-', 1..63
    // characters, not starting or ending with '-'; resolved by the process at start.
    std::size_t i = 0;
    while (ok && i <= host.size()) {
      const std::size_t j = std::min(host.find('.', i), host.size());
      const std::string label = host.substr(i, j - i);
      ok = !label.empty() && label.size() <= 63 && label.front() != '-' && label.back() != '-' &&
           std::all_of(label.begin(), label.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-'; });
      i = j + 1;
    }
    ok = ok && host.size() <= 253;
  }
  if (!ok) return "expected an IPv4 address or host name with an optional :PORT, got '" + text + "'";
  out.address = host;
  out.port = 0;
  if (colon != std::string::npos) {
    const std::string port = text.substr(colon + 1);
    const bool digits = !port.empty() && port.size() <= 5 && std::all_of(port.begin(), port.end(), is_digit);
    if (!digits || std::stoi(port) < 1 || std::stoi(port) > 65535) {
      return "port must be 1..65535, got '" + port + "' in '" + text + "'";
    }
    out.port = static_cast<std::uint16_t>(std::stoi(port));
  }
  return std::nullopt;
}

std::optional<std::string> override_discovery(const std::vector<std::string>& servers,
                                              const std::vector<std::string>& peers, Discovery& d) {
  if (!servers.empty() && !peers.empty()) return "give --discovery-server or --peer, not both";
  const auto parse = [](const std::vector<std::string>& texts, bool server, std::vector<Endpoint>& out) {
    out.clear();
    for (const auto& t : texts) {
      Endpoint e;
      if (auto why = parse_endpoint(t, e)) return std::optional<std::string>((server ? "--discovery-server: " : "--peer: ") + *why);
      if (server && e.port == 0) e.port = kDefaultDiscoveryServerPort;
      out.push_back(e);
    }
    return std::optional<std::string>();
  };
  if (!servers.empty()) {
    if (auto why = parse(servers, true, d.servers)) return why;
    d.mode = DiscoveryMode::kServer;
  }
  if (!peers.empty()) {
    if (auto why = parse(peers, false, d.peers)) return why;
    d.mode = DiscoveryMode::kPeers;
  }
  return std::nullopt;
}

std::string_view to_string(DiscoveryMode mode) {
  switch (mode) {
    case DiscoveryMode::kServer: return "server";
    case DiscoveryMode::kPeers: return "peers";
    case DiscoveryMode::kMulticast: break;
  }
  return "multicast";
}

MissionConfig parse_mission(const std::string& yaml, const std::string& file) {
  MissionConfig m;
  m.file = file;
  m.scenario.file = file;
  Node root = load_root(yaml, file);
  MapReader top(root);
  // A scenario or experiment file given where a mission belongs would otherwise run
  // the default mission: say what is missing instead.
  const Node section = top.at("mission");
  if (!section.defined()) section.fail("required section is missing: this is not a mission file");
  MapReader s(section);
  read_scenario_source(top, s, file, m.scenario);
  const auto names = scenario_names(m.scenario);
  if (auto v = s.at("scenario"); v.defined()) {
    m.scenario_id = v.as_string();
    if (std::find(names.begin(), names.end(), m.scenario_id) == names.end()) {
      std::string have;
      for (const auto& n : names) have += (have.empty() ? "" : ", ") + n;
      v.fail("no scenario '" + m.scenario_id + "' in the scenario set (have: " + have + ")");
    }
  } else if (std::find(names.begin(), names.end(), m.scenario_id) == names.end()) {
    m.scenario_id = names.front();
  }
  if (auto v = s.at("range_km"); v.defined()) m.range_m = positive_at_most(v, limits::kMaxRangeKm, "km") * 1000.0;
  if (auto v = s.at("relays"); v.defined()) {  // this mission's K: the scenario's relay.count, overridden
    m.scenario.relays = int_in(v, 1, limits::kMaxRelays);
    check_relays_fly(v, m.scenario);
  }
  if (auto v = s.at("algorithm"); v.defined()) {
    m.algorithm = algorithm_at(v);
    check_algorithms_fit(m.scenario, {m.algorithm}, {v});
  } else {
    check_algorithms_fit(m.scenario, {m.algorithm}, {section});
  }
  if (auto v = s.at("horizon"); v.defined()) {
    m.horizon = int_in(v, 1, limits::kMaxHorizon);
  }
  if (auto v = s.at("seed"); v.defined()) m.seed = seed_at(v);
  if (auto v = s.at("steps"); v.defined()) {
    m.scenario.steps = int_in(v, 1, limits::kMaxSteps);
    m.scenario.steps_set = true;
    check_steps_within_log(v, m.scenario);
  }
  if (auto v = s.at("time"); v.defined()) {
    const std::string t = v.as_string();
    if (t == "lockstep") {
      m.time = TimeMode::kLockstep;
    } else if (t == "realtime") {
      m.time = TimeMode::kRealTime;
    } else {
      v.fail("must be lockstep or realtime; got '" + t + "'");
    }
  }
  if (auto v = s.at("time_scale"); v.defined()) m.time_scale = number_in(v, limits::kMinTimeScale, limits::kMaxTimeScale, "");
  if (auto v = s.at("domain_id"); v.defined()) {
    const long long d = v.as_int();
    if (d < 0 || d > limits::kMaxDomainId) v.fail("must be within 0.." + std::to_string(limits::kMaxDomainId) + " (Fast DDS port mapping)");
    m.domain_id = static_cast<int>(d);
  }
  if (auto v = s.at("lease_s"); v.defined()) m.lease_s = number_in(v, limits::kMinLeaseS, limits::kMaxLeaseS, "s");
  if (auto v = s.at("lockstep_window"); v.defined()) {
    m.lockstep_window = int_at_least(v, 1);
    if (m.lockstep_window > 3) v.fail("must be <= 3 (the clock topic keeps 4 ticks)");
  }
  if (auto v = s.at("link"); v.defined()) {
    const std::string l = v.as_string();
    if (l != "lan" && l != "low_bandwidth") v.fail("must be lan or low_bandwidth; got '" + l + "'");
    m.low_bandwidth = l == "low_bandwidth";
  }
  if (auto v = s.at("qos_file"); v.defined()) {
    std::filesystem::path p(v.as_string());
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) v.fail("no such file: " + p.string());
    m.qos_file = p.string();
  }
  if (auto v = s.at("out"); v.defined()) {
    std::filesystem::path p(v.as_string());
    if (p.empty()) v.fail("must name a directory, not be empty");
    m.out_dir = p.string();
  }
  if (auto v = s.at("security"); v.defined()) {
    // DDS Security: the fleet's directory (configs/security/make-certs; docs/security.md).
    std::filesystem::path p(v.as_string());
    if (p.empty()) v.fail("must name a directory (configs/security/make-certs writes one)");
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
    std::error_code ec;
    if (!std::filesystem::is_directory(p, ec)) {
      v.fail("no such directory: " + p.string() + " (make one with configs/security/make-certs --out " + p.string() + ")");
    }
    m.security_dir = p.string();
  }
  if (auto v = s.at("namespace"); v.defined()) {
    m.mission_namespace = v.as_string();
    const auto& n = m.mission_namespace;
    const bool token = !n.empty() && std::isalpha(static_cast<unsigned char>(n[0])) &&
                       std::all_of(n.begin(), n.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
    if (!token) v.fail("must be a ROS 2 name token (a letter, then letters, digits or _); got '" + n + "'");
  }
  if (auto v = s.at("restart"); v.defined()) {
    const std::string r = v.as_string();
    if (r == "on-failure") {
      m.restart = true;
    } else if (r == "no") {
      m.restart = false;
    } else {
      v.fail("must be on-failure or no; got '" + r + "'");
    }
  }
  if (auto v = s.at("restart_limit"); v.defined()) m.restart_limit = int_in(v, 0, limits::kMaxRestarts);
  if (auto v = s.at("observers"); v.defined()) m.observers = int_in(v, 0, limits::kMaxObservers);
  read_discovery(s, m.discovery);
  if (const auto why = security_discovery_conflict(m)) {
    (s.has("discovery") ? s.at("discovery") : s.has("discovery_servers") ? s.at("discovery_servers") : s.node()).fail(*why);
  }
  if (auto v = s.at("origin"); v.defined()) {
    // The mission ENU frame's geodetic origin (autopilot adapters map each vehicle's
    // local NED frame through it; docs/deploy.md, "Autopilots").
    MapReader o(v);
    autopilot::Geodetic g;
    const Node lat = o.required("lat_deg");
    g.lat_deg = finite(lat);
    if (std::abs(g.lat_deg) > 85.0) lat.fail("must be within [-85, 85] degrees (the local frames degenerate at the poles)");
    const Node lon = o.required("lon_deg");
    g.lon_deg = finite(lon);
    if (std::abs(g.lon_deg) > 180.0) lon.fail("must be within [-180, 180] degrees");
    g.alt_m = within(o.required("alt_m"), limits::kMaxAltitudeM, "m");
    o.done();
    m.origin = g;
  }
  if (auto v = s.at("start"); v.defined()) {
    const std::string st = v.as_string();
    if (st != "auto" && st != "command") v.fail("must be auto or command; got '" + st + "'");
    m.start_on_command = st == "command";
  }
  s.done();
  top.done();
  // Before any work: what the services cannot fly.
  if (m.scenario.joint_mission_error) throw *m.scenario.joint_mission_error;
  return m;
}

std::optional<std::string> security_discovery_conflict(const MissionConfig& m) {
  if (m.security_dir.empty() || m.discovery.mode != DiscoveryMode::kServer) return std::nullopt;
  return "server discovery cannot carry a secure mission (security: is set): Fast DDS 2.9's fast-discovery-server has no "
         "identity, and secure participants refuse to exchange endpoints through it; use multicast or peers discovery";
}

MissionConfig load_mission(const std::string& path) { return parse_mission(detail::read_file(path), path); }

sim::RelaySettings relay_settings(const ScenarioConfig& c, sim::Algorithm algorithm, int horizon, double range_m,
                                  double step_s) {
  sim::RelaySettings rs;
  rs.algorithm = algorithm;
  rs.horizon_steps = horizon;
  rs.range_m = range_m;
  rs.step_s = step_s;
  rs.controls = c.controls;
  rs.uncertainty_k_s = c.uncertainty_k_s;
  rs.start_heading_rad = c.relay_start_heading_rad;
  rs.bridge_lookahead_s = c.bridge_lookahead_s;
  rs.filter.model = c.filter;
  // Trackers allowed to fly faster than the bank's plausibility limit raise it
  // (scenario.max_tracker_speed_mps; acceleration limits stay: finite differences of
  // logged positions are noisy).
  rs.filter.max_speed_mps = std::max(rs.filter.max_speed_mps, c.max_tracker_speed_mps);
  return rs;
}

sim::RunSettings run_settings(const ScenarioConfig& c, sim::Algorithm algorithm, int horizon, double range_m, double step_s,
                              std::uint64_t seed, std::size_t ordinal) {
  sim::RunSettings rs;
  rs.relay = relay_settings(c, algorithm, horizon, range_m, step_s);
  rs.sensors = c.sensors;
  rs.seed = sim::scenario_seed(seed, ordinal);  // the same noise for every algorithm
  rs.radio = c.radio;
  rs.radio.range_m = range_m;
  rs.radio.seed = derive_seed(rs.seed, kRadioStream);  // its own stream, the same for every algorithm
  rs.fleet.relays = c.relays;
  rs.fleet.coordination = c.coordination;
  return rs;
}

sim::RunSettings run_settings(const MissionConfig& m, double step_s, std::size_t ordinal) {
  return run_settings(m.scenario, m.algorithm, m.horizon, m.range_m, step_s, m.seed, ordinal);
}

std::string_view to_string(Preset p) { return p == Preset::kPaper ? "paper" : "online"; }

std::optional<Preset> parse_preset(std::string_view name) {
  if (name == "online") return Preset::kOnline;
  if (name == "paper") return Preset::kPaper;
  return std::nullopt;
}

std::vector<std::string> scenario_names(const ScenarioConfig& c) {
  std::vector<std::string> out;
  switch (c.source) {
    case TrajectorySource::kPublished:
      for (int k : c.published) out.push_back(std::to_string(k));
      break;
    case TrajectorySource::kFleet:
      out.emplace_back("1");
      break;
    case TrajectorySource::kRandom:
      for (int k = 1; k <= c.random_scenarios; ++k) out.push_back(std::to_string(k));
      break;
    case TrajectorySource::kFlightLog: {
      std::string n = std::filesystem::path(c.flight_log_path).stem().string();
      std::replace(n.begin(), n.end(), '_', '-');
      out.push_back(n);
      break;
    }
  }
  return out;
}

std::vector<mobility::Trajectory> build_trajectories(const ScenarioConfig& c) {
  std::vector<mobility::Trajectory> out;
  switch (c.source) {
    case TrajectorySource::kPublished:
      for (int k : c.published) {
        mobility::FleetSpec spec = mobility::published_scenario(k, c.seed);
        spec.steps = c.steps;
        spec.step_s = c.step_s;
        out.push_back(mobility::generate_trajectory(spec));
      }
      break;
    case TrajectorySource::kFleet: {
      mobility::FleetSpec spec;
      spec.name = "1";
      spec.trackers = c.trackers;
      spec.turn_interval_steps = c.turn_interval_steps;
      spec.step_s = c.step_s;
      spec.steps = c.steps;
      spec.seed = c.seed;
      out.push_back(mobility::generate_trajectory(spec));
      break;
    }
    case TrajectorySource::kRandom:
      for (int k = 1; k <= c.random_scenarios; ++k) {
        mobility::RandomFleetOptions o = c.random;
        o.step_s = c.step_s;
        o.steps = c.steps;
        o.turn_interval_steps = c.turn_interval_steps;
        mobility::FleetSpec spec = mobility::random_fleet(o, derive_seed(c.seed, static_cast<std::uint64_t>(k)));
        spec.name = std::to_string(k);
        out.push_back(mobility::generate_trajectory(spec));
      }
      break;
    case TrajectorySource::kFlightLog: {
      mobility::Trajectory t = loaded_matches(c) ? *c.loaded_flight_log.trajectory : flight_log_trajectory(c);
      if (c.steps_set && static_cast<std::size_t>(c.steps) < t.steps()) t.states.resize(static_cast<std::size_t>(c.steps));
      t.name = scenario_names(c).front();  // the file's stem; ids never hold '_'
      out.push_back(std::move(t));
      break;
    }
  }
  return out;
}

}  // namespace uavrelay::config
