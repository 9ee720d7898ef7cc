// Integration tests over loopback DDS: one process per UAV, a unique domain per
// test, every process started here killed and reaped by pid when the test ends.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sched.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <atomic>
#include <map>
#include <set>
#include <thread>
#include <sstream>

#include "common/service.hpp"
#include "process.hpp"
#include "run_tool.hpp"
#include "skip.hpp"
#include "temp_file.hpp"
#include "uavrelay_test_domains.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/build_info/build_info.hpp"
#include "uavrelay/mission/airframe.hpp"
#include "uavrelay/mission/protocol.hpp"
#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/radio/radio.hpp"
#include "uavrelay/security/identity.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/sim/run.hpp"
#include "uavrelay/transport/participant.hpp"
#include "uavrelay/transport/topics.hpp"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"
#include "uavrelay/autopilot/px4.hpp"
#include "uavrelay_msgs/msg/TrackerTelemetryPubSubTypes.h"
#include "uavrelay_msgs/msg/ClockTickPubSubTypes.h"
#include "uavrelay_msgs/msg/RelayPlanPubSubTypes.h"
#include "uavrelay_msgs/msg/RelayStatePubSubTypes.h"
#include "uavrelay_msgs/msg/RadioDeliveryPubSubTypes.h"
#include "common/cdr.hpp"
#include "uavrelay/mcap/reader.hpp"
#include "uavrelay_msgs/msg/SimTruthPubSubTypes.h"
#include "uavrelay_msgs/msg/TrackerEstimatePubSubTypes.h"

// LeakSanitizer: Fast DDS 2.9.1 leaks the identity handle (and its OpenSSL objects) of
// a participant that its own access control refuses (PKIDH::get_identity_handle, in
// libfastrtps, not our code); the refusal tests create such participants in this
// process. Only that allocation site is suppressed; every other leak still fails.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:eprosima::fastrtps::rtps::security::PKIDH::get_identity_handle\n";
}

using Catch::Contains;
using uavrelay::test::eventually;
using uavrelay::test::Process;
namespace fs = std::filesystem;
namespace domain = uavrelay_test::domain;
using namespace uavrelay;

namespace {
std::string bin(const std::string& name) { return std::string(UAVRELAY_BINARY_DIR) + "/bin/" + name; }

// The kernel's scheduling policy of every thread of every process whose command line
// matches `pattern` (pgrep -f), and how many processes matched.
std::pair<std::set<int>, int> policies_of(const std::string& pattern) {
  const auto pids = uavrelay::test::run_shell("pgrep -f -- '" + pattern + "'").out;
  std::set<int> policies;
  int processes = 0;
  std::istringstream in(pids);
  for (std::string pid; in >> pid;) {
    ++processes;
    std::error_code ec;
    for (const auto& task : fs::directory_iterator(fs::path("/proc") / pid / "task", ec)) {
      const int policy = sched_getscheduler(std::stoi(task.path().filename().string()));
      if (policy >= 0) policies.insert(policy & ~SCHED_RESET_ON_FORK);
    }
  }
  return {policies, processes};
}

fs::path fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("uavrelay-svc-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A mission file for published scenario `scenario`, `steps` steps, on `domain`.
std::string mission_yaml(const fs::path& dir, int domain, int steps, const std::string& extra = "",
                    const std::string& algorithm = "hybrid", int horizon = 4, int scenario = 1) {
  const auto path = (dir / "mission.yaml").string();
  std::ofstream(path) << "mission:\n"
                      << "  scenario_file: " << UAVRELAY_SOURCE_DIR << "/configs/scenarios/published.yaml\n"
                      << "  scenario: \"" << scenario << "\"\n  range_km: 100\n  algorithm: " << algorithm
                      << "\n  horizon: " << horizon << "\n  seed: 1\n  steps: " << steps << "\n  domain_id: " << domain
                      << "\n  lease_s: 1.0\n  out: " << (dir / "out").string() << "\n"
                      << extra;
  return path;
}

int ctl(const std::string& mission, std::vector<std::string> args, const fs::path& log);  // below

// configs/scenarios/wandering.yaml's trackers (links come and go) at one range, with
// `network_extra` (indented keys of network:) after it; written to dir/wandering.yaml.
fs::path wandering_scenario(const fs::path& dir, int range_km, const std::string& network_extra) {
  const auto path = dir / "wandering.yaml";
  std::ofstream(path) << "scenario:\n  source: random\n  seed: 12\n  step_s: 2.0\n  steps: 5120\n  turn_interval_steps: 32\n"
                      << "  random:\n    trackers: 3\n    scenarios: 20\n    start_radius_m: 3000\n"
                      << "    speeds_mps: [15, 20, 25]\n    turn_set_deg: [-90, -45, 0, 45, 90]\n"
                      << "network:\n  ranges_km: [" << range_km << "]\n" << network_extra;
  return path;
}
// A lockstep mission over wandering_scenario's scenario 3 at 5 km, F = 2, seed 1, with
// `extra` (indented mission keys); written to dir/mission.yaml, whose path it returns.
std::string wandering_mission(const fs::path& dir, const fs::path& scenario, const std::string& algorithm, int steps, int domain,
                              const std::string& extra = "") {
  const auto m = (dir / "mission.yaml").string();
  std::ofstream(m) << "mission:\n  scenario_file: " << scenario.string() << "\n  scenario: \"3\"\n  range_km: 5\n"
                   << "  algorithm: " << algorithm << "\n  horizon: 2\n" << extra << "  seed: 1\n  steps: " << steps
                   << "\n  domain_id: " << domain << "\n  lease_s: 1.0\n  out: " << (dir / "out").string() << "\n";
  return m;
}
using uavrelay::test::slurp;
using uavrelay::test::split_csv;

// The in-process engine's trace for the same mission: what the services must reproduce.
std::string in_process_trace(const std::string& mission_file) {
  const auto m = config::load_mission(mission_file);
  auto trajs = config::build_trajectories(m.scenario);
  std::size_t ordinal = 0;
  while (trajs[ordinal].name != m.scenario_id) ++ordinal;
  const auto settings = config::run_settings(m, trajs[ordinal].step_s, ordinal);
  const auto run = sim::run_online(trajs[ordinal], settings);
  std::ostringstream out;
  sim::write_trace(out, run, trajs[ordinal].trackers());
  return out.str();
}

long count_lines(const fs::path& p) {
  std::ifstream f(p);
  long n = 0;
  for (std::string l; std::getline(f, l);) ++n;
  return n;
}

// The trace rows (after the header) as vectors of fields.
std::vector<std::vector<std::string>> rows_of(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(f, line)) rows.push_back(split_csv(line));
  return rows;
}

std::vector<std::string> rows_header(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  return split_csv(line);
}

// The recorder's summary row, parsed by the library's own reader.
sim::SummaryRow summary_of(const fs::path& out) {
  std::ifstream f(out / "summary.csv");
  std::string header, line;
  std::getline(f, header);
  std::getline(f, line);
  REQUIRE(header == sim::kSummaryHeader);
  const auto row = sim::parse_summary_line(line);
  REQUIRE(row);
  return *row;
}
std::size_t col(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  REQUIRE(it != header.end());
  return static_cast<std::size_t>(it - header.begin());
}

// The exit statuses the README's table gives for what a run recorded: tests whose
// faults land at a moment DDS decides (a kill between two writes, a restart racing a
// wait) check each process against these, exactly, from independent evidence (the
// trace's marks, the reasons a process logs), never "0 or 3". The one-process mission
// harness (tests/mission/test_mission_harness.cpp) pins each fault's exact outcome.
/// The recorder's (mission::recording_status): 3 when a row of `trace` is marked
/// incomplete or its log (or the launcher's) says the recording lacks a relay's last
/// plan, else 0.
int recorder_status_for(const fs::path& trace, const std::string& recorder_log) {
  if (recorder_log.find("did not arrive: the recording ends at step") != std::string::npos) return 3;
  const auto header = rows_header(trace);
  const auto missing = col(header, "missing");
  for (const auto& r : rows_of(trace)) {
    if (r[missing] != "none") return 3;
  }
  return 0;
}
/// A tracker's or relay's: 3 when its log gives a reason (steps skipped by it, or in
/// lockstep steps flown without telemetry or a peer's plan), else 0.
int follower_status_for(const std::string& log) {
  const bool reason = log.find("steps were skipped by this process") != std::string::npos ||
                      log.find("(lockstep: those steps are incomplete)") != std::string::npos;
  return reason ? 3 : 0;
}

// CPU time (user + system) a process used so far, in seconds, from /proc/<pid>/stat.
double cpu_seconds(pid_t pid) {
  const std::string text = slurp("/proc/" + std::to_string(pid) + "/stat");
  const auto close = text.rfind(')');  // the command name may hold spaces
  REQUIRE(close != std::string::npos);
  std::istringstream rest(text.substr(close + 2));
  std::vector<std::string> fields;
  for (std::string x; rest >> x;) fields.push_back(x);
  REQUIRE(fields.size() > 13);  // fields 14 and 15 of stat (utime, stime) are 11 and 12 here
  return static_cast<double>(std::stol(fields[11]) + std::stol(fields[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// Publishes telemetry with another UAV's id on tracker `topic_id`'s topic, paced at
// `rate_hz` (in bursts of 100 per millisecond at 100 000/s), until stopped.
// Resident memory of a process (VmRSS, kB); 0 once it is gone.
long rss_kb(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      f >> kb;
      return kb;
    }
    std::getline(f, key);
  }
  return 0;
}

// The largest resident memory of a process while it lives, sampled every 20 ms.
class PeakRss {
 public:
  explicit PeakRss(pid_t pid) : thread_([this, pid] {
      while (!stop_) {
        peak_kb_ = std::max(peak_kb_.load(), rss_kb(pid));
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }) {}
  ~PeakRss() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] long peak_kb() const { return peak_kb_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<long> peak_kb_{0};
  std::thread thread_;
};

class Flood {
 public:
  Flood(int domain, std::uint32_t topic_id, double rate_hz)
      : participant_({domain, "flood", std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml", "", {}, {}}),
        writer_(participant_.writer<uavrelay_msgs::msg::TrackerTelemetryPubSubType>(transport::Topics().telemetry(topic_id),
                                                                                     transport::kTelemetryQos)),
        thread_([this, rate_hz] { run(rate_hz); }) {}
  ~Flood() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] long written() const { return written_.load(); }
  [[nodiscard]] double seconds() const { return seconds_.load(); }

 private:
  void run(double rate_hz) {
    uavrelay_msgs::msg::TrackerTelemetry m;
    m.uav_id(9);  // no such tracker: rejected as a wrong id, whatever the step
    m.step(1);
    const auto t0 = std::chrono::steady_clock::now();
    long n = 0;
    while (!stop_) {
      for (int i = 0; i < 100; ++i) {
        m.step(n);
        if (writer_.write(m)) ++n;
      }
      written_ = n;
      const auto due = t0 + std::chrono::duration<double>(static_cast<double>(n) / rate_hz);
      std::this_thread::sleep_until(due);
    }
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  transport::Participant participant_;
  transport::Writer<uavrelay_msgs::msg::TrackerTelemetryPubSubType> writer_;
  std::atomic<bool> stop_{false};
  std::atomic<long> written_{0};
  std::atomic<double> seconds_{0.0};
  std::thread thread_;
};

// Starts recorder, relay and trackers 1..3 of a mission (not the clock).
struct Swarm {
  std::string mission;
  fs::path dir;
  std::vector<std::unique_ptr<Process>> procs;
  std::map<std::string, Process*> by_name;
  void start(const std::string& name, std::vector<std::string> argv) {
    procs.push_back(std::make_unique<Process>(std::move(argv), (dir / (name + ".log")).string()));
    by_name[name] = procs.back().get();
  }
  void tracker(int id) {
    start("tracker" + std::to_string(id), {bin("uavrelay-tracker"), "--id", std::to_string(id), "--config", mission});
  }
  void relay() { start("relay", {bin("uavrelay-relay"), "--config", mission}); }
  void all_but_clock() {
    start("recorder", {bin("uavrelay-recorder"), "--config", mission});
    relay();
    for (int i = 1; i <= 3; ++i) tracker(i);
  }
  Process& clock(std::vector<std::string> extra = {}) {
    std::vector<std::string> a{bin("uavrelay-clock"), "--config", mission};
    a.insert(a.end(), extra.begin(), extra.end());
    start("clock", a);
    return *by_name["clock"];
  }
  /// Everyone, tracker 1 fed by the PX4 of namespace px4_1 (--source px4): returns the clock.
  Process& with_px4_tracker1() {
    start("recorder", {bin("uavrelay-recorder"), "--config", mission});
    relay();
    start("tracker1", {bin("uavrelay-tracker"), "--id", "1", "--config", mission, "--source", "px4", "--px4-namespace", "px4_1"});
    tracker(2);
    tracker(3);
    return clock();
  }
  /// Everyone, the clock paced at 100 steps/s: time to act mid-run whatever the machine.
  Process& paced() {
    all_but_clock();
    return clock({"--max-steps-per-s", "100"});
  }
};
}  // namespace

TEST_CASE("lockstep multi-process run writes the in-process trace bit for bit", "[services][lockstep]") {
  const auto dir = fresh_dir("lockstep");
  const std::string m = mission_yaml(dir, domain::lockstep_trace, 400);
  Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (dir / "launch.log").string());
  REQUIRE(launch.wait(240) == 0);
  INFO(launch.log());
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  REQUIRE(fs::exists(trace));
  const std::string got = slurp(trace);
  REQUIRE(count_lines(trace) == 401);
  REQUIRE(got == in_process_trace(m));
  REQUIRE_THAT(launch.log(), Contains("connectivity summary"));
  REQUIRE_THAT(launch.log(), Contains("telemetry samples rejected by the relay: 0"));
  // Summary row = the experiment's format and a recomputation from the trace.
  const auto summary = slurp(dir / "out" / "summary.csv");
  REQUIRE_THAT(summary, Contains(std::string(sim::kSummaryHeader)));
  REQUIRE_THAT(summary, Contains("1,100000,hybrid,4,400,"));
}

namespace {
// A mission of published scenario `scenario` flying `relays` relays (mission.relays),
// bridge F = 2 at `range_km`.
std::string relays_mission(const fs::path& dir, int domain, int steps, int relays, int scenario = 5, int range_km = 100) {
  const std::string path = mission_yaml(dir, domain, steps, "  relays: " + std::to_string(relays) + "\n", "bridge", 2, scenario);
  std::string text = slurp(path);
  text.replace(text.find("range_km: 100"), 13, "range_km: " + std::to_string(range_km));
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("two relays in lockstep: two processes exchanging plans write the in-process trace bit for bit",
          "[services][lockstep][fleet]") {
  const auto dir = fresh_dir("relays-lockstep");
  const std::string m = relays_mission(dir, domain::two_relays_lockstep, 400, 2);
  Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (dir / "launch.log").string());
  REQUIRE(launch.wait(240) == 0);
  INFO(launch.log());
  REQUIRE_THAT(launch.log(), Contains("relay1   | info: complete at step 399"));
  REQUIRE_THAT(launch.log(), Contains("relay2   | info: complete at step 399"));
  const fs::path trace = dir / "out" / "traces" / "5_100_bridge_F2_K2.csv";
  REQUIRE(fs::exists(trace));
  REQUIRE(count_lines(trace) == 401);
  REQUIRE(slurp(trace) == in_process_trace(m));
  // Not two copies of one relay: they fly apart (relay 2 plans on relay 1's plan).
  const auto rows = rows_of(trace);
  const auto header = rows_header(trace);
  const auto& last = rows.back();
  const double apart = std::hypot(std::stod(last[col(header, "relay_x_m")]) - std::stod(last[col(header, "relay2_x_m")]),
                                  std::stod(last[col(header, "relay_y_m")]) - std::stod(last[col(header, "relay2_y_m")]));
  REQUIRE(apart > 5000.0);
  REQUIRE(fs::exists(dir / "out" / "relay1_samples.csv"));
  REQUIRE(fs::exists(dir / "out" / "relay2_samples.csv"));
  REQUIRE_THAT(slurp(dir / "out" / "provenance.csv"), Contains("relays,2 sequential"));
}

// (A relay deaf to a tracker, and a relay that never hears the other's plans, in
// lockstep: the mission harness's exact scenarios, tests/mission/test_mission_harness.cpp.)
// Real time: a plan that does not arrive is an event (a field radio loses plans), never
// an incomplete step: relay 1 cannot hear relay 2's plans (the test-only
// --deaf-to-relay), so from step 1 on it plans every step without the plan of relay 2
// (whose writer lives). The mission keeps status 0 and says how many (step, relay)
// pairs were planned so, in summary.csv and the launcher's last line: relay 1's 99 and
// whatever relay 2 missed of relay 1's on this machine, counted by each relay.
TEST_CASE("two relays in real time: plans that do not arrive are events, counted in the summary and the last line, status 0",
          "[services][realtime][fleet]") {
  const auto dir = fresh_dir("relays-realtime-plans");
  const std::string m = mission_yaml(dir, domain::two_relays_realtime_plans, 100, "  relays: 2\n  time: realtime\n  time_scale: 20\n",
                                     "bridge", 2, 5);
  Process launch({bin("uavrelay-launch"), m, "--no-plots", "--child-args", "relay1=--deaf-to-relay 2"}, (dir / "launch.log").string());
  const int rc = launch.wait(240);
  const std::string log = launch.log();
  INFO(log);
  // What each relay says it planned without, at its end (none: that relay missed nothing).
  const auto missed_by = [&](const std::string& relay) -> long {
    const std::string key = relay + " | warning: planned without another relay's plan at ";
    const auto at = log.find(key);
    return at == std::string::npos ? 0 : std::stol(log.substr(at + key.size()));
  };
  REQUIRE_THAT(log, Contains("relay1   | warning: planned without another relay's plan at 99 steps: relay 2 at 99 steps (real time: events)"));
  const long total = missed_by("relay1  ") + missed_by("relay2  ");
  REQUIRE(rc == 0);
  const auto summary = summary_of(dir / "out");
  REQUIRE(summary.status == sim::RunStatus::kComplete);
  REQUIRE(summary.totals.incomplete_steps == 0);
  REQUIRE(summary.totals.plans_missed == total);
  REQUIRE_THAT(log, Contains("mission status 0: complete (100 steps recorded, 0 incomplete, " + std::to_string(total) +
                             " relay steps planned without a peer's plan)"));
  // The trace marks none of them: in real time a late plan is not lost data.
  const fs::path trace = dir / "out" / "traces" / "5_100_bridge_F2_K2.csv";
  const auto header = rows_header(trace);
  for (const auto& r : rows_of(trace)) REQUIRE(r[col(header, "missing")] == "none");
}

TEST_CASE("two relays: the live view serves both relays' topics and draws every step", "[services][fleet][viewing]") {
  const auto dir = fresh_dir("relays-view");
  const std::string m = relays_mission(dir, domain::two_relays_view, 200, 2);
  Process view({bin("uavrelay-view"), "--config", m, "--port", "0", "--exit-after-mission"}, (dir / "view.log").string());
  REQUIRE(eventually([&] { return view.log().find("showing the mission") != std::string::npos; }, 60));
  Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (dir / "launch.log").string());
  REQUIRE(launch.wait(240) == 0);
  REQUIRE(view.wait(60) == 0);
  INFO(view.log());
  // Each step drawn once its two relay states and relay 1's estimates were in.
  REQUIRE_THAT(view.log(), Contains("stopping: 200 scenes shown, the last step 199"));
  // Both relays' state, estimates and plan topics are served: 3 trackers x 2 + 2 relays x 3 + the scene
  // and the timeline.
  REQUIRE_THAT(view.log(), Contains("14 channels"));
}

TEST_CASE("malformed telemetry is rejected, counted and never fused", "[services][faults]") {
  const auto dir = fresh_dir("malformed");
  // start: command, sent once the relay matched the rogue (below): every rogue sample
  // is then judged before step 0, however late matching is on a loaded machine.
  const std::string m = mission_yaml(dir, domain::malformed_telemetry, 300, "  start: command\n");
  // A rogue publisher on tracker 2's topic, TRANSIENT_LOCAL so the relay gets its
  // samples whenever it matches: NaN and absurd values, a sample claiming another
  // UAV's id, and an exact copy of tracker 2's first sample (a duplicate stamp).
  transport::Participant rogue({domain::malformed_telemetry, "rogue", std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml", "", {}, {}});
  auto w = rogue.writer<uavrelay_msgs::msg::TrackerTelemetryPubSubType>(transport::Topics().telemetry(2),
                                                                         transport::kTelemetryQos);
  const auto cfg = config::load_mission(m);
  const auto traj = config::build_trajectories(cfg.scenario).front();
  sim::TrackerNode twin(2, cfg.scenario.sensors, sim::scenario_seed(cfg.seed, 0));
  const auto first = twin.sense(traj.states[0][1], 0.0);
  const auto publish = [&](const estimation::TelemetrySample& s, std::int64_t step) {
    auto msg = services::to_message(s, step);  // what a tracker process sends
    REQUIRE(w.write(msg));
  };
  auto bad = first;
  bad.position_m.x() = std::nan("");
  publish(bad, -9);
  bad = first;
  bad.accel_mps2.y() = std::numeric_limits<double>::infinity();
  publish(bad, -8);
  bad = first;
  bad.velocity_mps = estimation::Vec3(4000.0, 0.0, 0.0);
  publish(bad, -7);
  bad = first;
  bad.accel_mps2 = estimation::Vec3(0.0, 900.0, 0.0);
  publish(bad, -6);
  bad = first;
  bad.id = 3;  // tracker 3's id on tracker 2's topic
  publish(bad, -5);
  publish(first, 0);  // identical to the real step-0 sample: one of the two is a duplicate
  // Wrong but well-formed: a stamp far in the future (would make every later genuine
  // sample "out of order"), a step far in the future (would stop the relay waiting
  // for tracker 2), and a 5000 km jump 1 s after the first sample (would drag the
  // estimate away).
  bad = first;
  bad.stamp_s = 1.0e9;
  publish(bad, 0);
  publish(first, 1'000'000'000'000);
  auto jump = first;
  jump.stamp_s = 1.0;
  jump.position_m.x() += 5.0e6;
  publish(jump, 0);
  Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (dir / "launch.log").string());
  REQUIRE(eventually([&] { return w.matched() >= 1 && launch.log().find("waiting for a START command") != std::string::npos; }, 120));
  REQUIRE(ctl(m, {"start"}, dir / "start.log") == 0);
  const int rc = launch.wait(240);
  const std::string log = launch.log();
  INFO(log);
  REQUIRE(rc == 0);
  REQUIRE_THAT(log, Contains("position_m[0] = nan is not finite"));
  REQUIRE_THAT(log, Contains("accel_mps2[1] = inf is not finite"));
  REQUIRE_THAT(log, Contains("|velocity_mps| = 4000.0 > 150"));
  REQUIRE_THAT(log, Contains("|accel_mps2| = 900.0 > 100"));
  REQUIRE_THAT(log, Contains("rt/tracker2/telemetry (uav_id 3"));
  REQUIRE_THAT(log, Contains("t_s = 1000000000 later than the mission time"));
  REQUIRE_THAT(log, Contains("step beyond the current step"));
  REQUIRE_THAT(log, Contains("inconsistent with the filter's prediction"));
  REQUIRE_THAT(log, Contains("telemetry samples rejected by the relay: 9"));
  const std::string counts = slurp(dir / "out" / "relay_samples.csv");
  REQUIRE_THAT(counts, Contains("2,rejected_non_finite,2"));
  REQUIRE_THAT(counts, Contains("2,rejected_implausible,2"));
  REQUIRE_THAT(counts, Contains("2,rejected_duplicate,1"));
  REQUIRE_THAT(counts, Contains("0,rejected_unknown_id,1"));
  REQUIRE_THAT(counts, Contains("2,rejected_future_stamp,1"));
  REQUIRE_THAT(counts, Contains("2,rejected_future_step,1"));
  REQUIRE_THAT(counts, Contains("2,rejected_innovation,1"));
  // Nothing bad reached a filter: the trace is the clean in-process one.
  REQUIRE(slurp(dir / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(m));
}

TEST_CASE("the launcher flies on when a UAV dies and restarts it, aborts without the recorder, and on Ctrl-C, lockstep children under SCHED_BATCH", "[services][launch]") {
  const auto dir = fresh_dir("launch");
  {
    const std::string m = mission_yaml(dir, domain::launcher_restarts, 400);
    // The launcher's own failure lines on stderr, the processes' output on stdout.
    Process launch({bin("uavrelay-launch"), m, "--no-plots", "--child-args", "tracker2=--crash-after-step 50"},
                   (dir / "fail.log").string(), (dir / "fail.stderr").string());
    const int rc = launch.wait(120);
    const std::string log = launch.log();
    const std::string err = slurp(dir / "fail.stderr");
    INFO(log << "\nstderr:\n" << err);
    REQUIRE_THAT(log, Contains("tracker2 | warning: crashing after step 50"));
    REQUIRE_THAT(err, Contains("tracker2 died (killed by signal 9): the mission flies on; restarting it in 0.5 s"));
    REQUIRE_THAT(err, Contains("tracker2: restarting"));
    REQUIRE_THAT(err, Contains("UAV processes that died during the mission: tracker2"));
    REQUIRE_THAT(log, !Contains("tracker2 died ("));
    const auto rows = rows_of(dir / "out" / "traces" / "1_100_hybrid_F4.csv");
    REQUIRE(rows.size() == 400);  // the mission flew to the end
    const auto header = rows_header(dir / "out" / "traces" / "1_100_hybrid_F4.csv");
    REQUIRE(rows.back()[col(header, "tracker2_heard")] == "1");  // fused again after the restart
    // 3 when the recording has marked rows or the clock went on without tracker 2.
    const bool incomplete = summary_of(dir / "out").totals.incomplete_steps > 0 ||
                            log.find("clock    | warning: went on without") != std::string::npos;
    REQUIRE(rc == (incomplete ? 3 : 0));
    REQUIRE_THAT(rc == 0 ? log : err, Contains("mission status " + std::to_string(rc)));
  }
  {
    const auto d2 = dir / "recorder-dies";
    fs::create_directories(d2);
    const std::string m = mission_yaml(d2, domain::launcher_no_recorder, 3000);
    Process launch({bin("uavrelay-launch"), m, "--no-plots", "--child-args", "clock=--max-steps-per-s 100"},
                   (d2 / "launch.log").string());
    REQUIRE(eventually([&] { return count_lines(d2 / "out" / "traces" / "1_100_hybrid_F4.csv") > 20; }, 60));
    // Lockstep: every thread of the six processes runs under SCHED_BATCH (--scheduling auto).
    const auto [policies, processes] = policies_of("uavrelay-[a-z]*.*[-]-domain " + std::to_string(domain::launcher_no_recorder));
    REQUIRE(processes == 6);
    REQUIRE(policies == std::set<int>{SCHED_BATCH});
    REQUIRE(std::system(("pkill -KILL -f -- 'uavrelay-recorder.*[-]-domain " + std::to_string(domain::launcher_no_recorder) + "'").c_str()) == 0);
    REQUIRE(launch.wait(60) == 4);
    INFO(launch.log());
    REQUIRE_THAT(launch.log(), Contains("recorder died (killed by signal 9): the mission cannot go on without it; aborting"));
  }
  {
    const auto d2 = dir / "ctrl-c";
    fs::create_directories(d2);
    const std::string m = mission_yaml(d2, domain::launcher_realtime_policy, 5000, "  time: realtime\n  time_scale: 20\n");
    Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (d2 / "launch.log").string());
    REQUIRE(eventually([&] { return launch.log().find("participants ready") != std::string::npos; }, 60));
    // Real time: the policy the launcher was started with (this test's, SCHED_OTHER
    // unless the test itself runs under chrt).
    const auto [policies, processes] = policies_of("uavrelay-[a-z]*.*[-]-domain " + std::to_string(domain::launcher_realtime_policy));
    REQUIRE(processes == 6);
    REQUIRE(policies == std::set<int>{sched_getscheduler(0)});
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    launch.signal(SIGINT);
    REQUIRE(launch.wait(30) == 130);
    INFO(launch.log());
    REQUIRE_THAT(launch.log(), Contains("interrupted: stopping every process"));
    REQUIRE_THAT(launch.log(), Contains("mission status 130"));
  }
  {
    const auto d2 = dir / "launcher-killed";
    fs::create_directories(d2);
    const std::string m = mission_yaml(d2, domain::launcher_interrupt, 3000);
    Process launch({bin("uavrelay-launch"), m, "--no-plots", "--child-args", "clock=--max-steps-per-s 100"},
                   (d2 / "launch.log").string());
    REQUIRE(eventually([&] { return launch.log().find("participants ready") != std::string::npos; }, 60));
    launch.signal(SIGKILL);
    REQUIRE(launch.wait(10) == 128 + SIGKILL);
    // Its children notice (PR_SET_PDEATHSIG) and stop: no orphans.
    REQUIRE(eventually([] { return std::system(("pgrep -f -- '[-]-domain " + std::to_string(domain::launcher_interrupt) + "' > /dev/null").c_str()) != 0; }, 20));
  }
  // Every child is gone: nothing on these test domains is left running (a child being
  // stopped may take a moment to exit on a loaded machine: waited for, not timed).
  for (const int d : {domain::launcher_restarts, domain::launcher_realtime_policy, domain::launcher_no_recorder}) {
    const std::string domain = "[-]-domain " + std::to_string(d);  // [-]: the pattern does not match pgrep's shell
    const std::string cmd = std::string("pgrep -f -- '") + domain + "' > /dev/null";
    INFO(domain);
    REQUIRE(eventually([&] { return std::system(cmd.c_str()) != 0; }, 20));
  }
}

TEST_CASE("missions on one domain: a second one with the same namespace is refused, namespaces fly side by side",
          "[services][isolation]") {
  const auto dir = fresh_dir("isolation");
  const auto a = dir / "a", b = dir / "b";
  fs::create_directories(a);
  fs::create_directories(b);
  {
    const std::string ma = mission_yaml(a, domain::same_namespace_refused, 300);
    Process first({bin("uavrelay-launch"), ma, "--no-plots", "--child-args", "clock=--max-steps-per-s 30"},
                  (a / "launch.log").string());
    REQUIRE(eventually([&] { return first.log().find("participants ready") != std::string::npos; }, 60));
    const std::string mb = mission_yaml(b, domain::same_namespace_refused, 300);
    Process second({bin("uavrelay-launch"), mb, "--no-plots"}, (b / "launch.log").string());
    REQUIRE(second.wait(60) == 2);
    INFO(second.log());
    REQUIRE_THAT(second.log(), Contains("another mission is running on DDS domain " + std::to_string(domain::same_namespace_refused)));
    REQUIRE_THAT(second.log(), Contains((a / "mission.yaml").string()));  // names the one running
    REQUIRE(first.wait(120) == 0);  // untouched
    REQUIRE(slurp(a / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(ma));
  }
  {
    const std::string ma = mission_yaml(a, domain::namespaces_side_by_side, 300, "  namespace: alpha\n");
    const std::string mb = mission_yaml(b, domain::namespaces_side_by_side, 300, "  namespace: bravo\n", "bridge", 2, 6);
    Process first({bin("uavrelay-launch"), ma, "--no-plots"}, (a / "ns.log").string());
    Process second({bin("uavrelay-launch"), mb, "--no-plots"}, (b / "ns.log").string());
    REQUIRE(first.wait(120) == 0);
    REQUIRE(second.wait(120) == 0);
    REQUIRE(slurp(a / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(ma));
    REQUIRE(slurp(b / "out" / "traces" / "6_100_bridge_F2.csv") == in_process_trace(mb));
  }
}

// The simulated radio (uavrelay-radio): wandering trackers at R = 5 km, the disk radio
// with link loss and a delay of one step per hop, so samples are dropped, delayed by
// one to three steps and fused late; the relay hears only what the radio delivers.
TEST_CASE("lockstep with the disk radio: the radio process drops and delays telemetry, the trace is the in-process one bit for bit",
          "[services][lockstep][radio]") {
  const auto dir = fresh_dir("radio");
  const auto scenario =
      wandering_scenario(dir, 5, "  radio:\n    model: disk\n    link_loss: 0.05\n    per_hop_delay_steps: 1\n");
  const auto m = wandering_mission(dir, scenario, "regain", 300, domain::lockstep_radio);
  Process launch({bin("uavrelay-launch"), m, "--no-plots", "--mcap"}, (dir / "launch.log").string());
  REQUIRE(launch.wait(240) == 0);
  INFO(launch.log());
  REQUIRE_THAT(launch.log(), Contains("radio    | info: domain " + std::to_string(domain::lockstep_radio) + ", radio disk"));
  // The recording holds the radio's decisions beside the other topics (channel and schema).
  const std::string mcap = slurp(dir / "out" / "mission.mcap");
  REQUIRE(mcap.find("/sim/radio") != std::string::npos);
  REQUIRE(mcap.find("uavrelay_msgs/msg/RadioDelivery") != std::string::npos);
  const fs::path trace = dir / "out" / "traces" / "3_5_regain_F2_disk.csv";  // the radio in the name, as experiments
  REQUIRE(fs::exists(trace));
  REQUIRE(slurp(trace) == in_process_trace(m));
  // And the radio did something: steps where a tracker was not heard, samples fused
  // late (age above one step while heard), and outages in the summary.
  const auto header = rows_header(trace);
  long not_heard = 0, late = 0;
  for (const auto& r : rows_of(trace)) {
    for (int i = 1; i <= 3; ++i) {
      const bool heard = r[col(header, "tracker" + std::to_string(i) + "_heard")] == "1";
      not_heard += heard ? 0 : 1;
      late += heard && std::stod(r[col(header, "tracker" + std::to_string(i) + "_age_s")]) >= 2.0 ? 1 : 0;
    }
  }
  CHECK(not_heard > 30);
  CHECK(late > 100);
  REQUIRE_THAT(launch.log(), Contains("not delivered by the radio"));
  // The recording says where it came from, the radio too (as an experiment's outputs).
  const std::string prov = slurp(dir / "out" / "provenance.csv");
  REQUIRE_THAT(prov, Contains("program,uavrelay-recorder\n"));
  REQUIRE_THAT(prov, Contains("radio,disk\n"));
  REQUIRE_THAT(prov, Contains("seed,1\n"));
}

// The simulated radio in real time (issue #35, item 4): the radio decides each step as
// its tick arrives and the relay's gate drops what it cut. Checked cell by cell against
// the radio's own decisions (recorded in the MCAP): a step and tracker the radio cut is
// never heard and never late; one heard or late was delivered; a delivered sample is
// heard at its step or marked late (it came over the network after its step was
// fused), but for samples the filters refused. Tracker 2 is frozen (SIGSTOP) until the
// clock goes on without it, so the steps it skipped were delivered and never came:
// each of them is late, exactly. Event-driven: no wall-clock bound decides the outcome.
TEST_CASE("real time with the disk radio: cut steps are never heard, delivered samples that came after their step are marked late",
          "[services][realtime][radio]") {
  const auto dir = fresh_dir("radio-realtime");
  const auto scenario = wandering_scenario(dir, 5, "  radio:\n    model: disk\n    link_loss: 0.05\n");
  const auto m = wandering_mission(dir, scenario, "regain", 400, domain::realtime_radio, "  time: realtime\n  time_scale: 20\n");
  Swarm s{m, dir, {}, {}};
  s.start("recorder", {bin("uavrelay-recorder"), "--config", m, "--mcap", "mission.mcap"});
  s.relay();
  for (int i = 1; i <= 3; ++i) s.tracker(i);
  s.start("radio", {bin("uavrelay-radio"), "--config", m});
  Process& clock = s.clock();
  const fs::path trace = dir / "out" / "traces" / "3_5_regain_F2_disk.csv";
  REQUIRE(eventually([&] { return count_lines(trace) > 60; }, 60));
  s.by_name["tracker2"]->signal(SIGSTOP);
  const bool declared = eventually([&] { return clock.log().find("tracker2 silent for") != std::string::npos; }, 60);
  s.by_name["tracker2"]->signal(SIGCONT);
  REQUIRE(declared);
  REQUIRE(clock.wait(240) == 3);  // it went on without tracker 2
  INFO(s.by_name["radio"]->log());
  REQUIRE(s.by_name["radio"]->wait(60) == 0);
  REQUIRE_THAT(s.by_name["radio"]->log(), Contains("complete at step 399: "));
  INFO(s.by_name["relay"]->log());
  REQUIRE(s.by_name["relay"]->wait(60) == 0);  // real time: misses are events
  REQUIRE(s.by_name["recorder"]->wait(60) == 3);  // rows without tracker 2's truth
  REQUIRE(s.by_name["tracker2"]->wait(60) == 3);
  for (int i : {1, 3}) REQUIRE(s.by_name["tracker" + std::to_string(i)]->wait(60) == 0);

  // The radio's decisions, step by step, from the recording.
  const auto rec = mcap::read_file(dir / "out" / "mission.mcap");
  const auto* channel = rec.channel("/sim/radio");
  REQUIRE(channel != nullptr);
  std::map<long, std::vector<bool>> delivered;
  for (const auto& msg : rec.messages) {
    if (msg.channel != channel->id) continue;
    const auto d = services::from_cdr<uavrelay_msgs::msg::RadioDeliveryPubSubType>(msg.data);
    REQUIRE(d.delivered().size() == 3);
    for (const auto delay : d.delay_steps()) REQUIRE(delay == 0);  // (no per-hop delay: a sample is due at its own step)
    delivered[static_cast<long>(d.step())] = d.delivered();
  }
  REQUIRE(delivered.size() == 400);  // every step decided
  REQUIRE(delivered.begin()->first == 0);
  REQUIRE(delivered.rbegin()->first == 399);

  const auto header = rows_header(trace);
  const auto rows = rows_of(trace);
  REQUIRE(rows.size() == 400);
  long cut = 0, heard_cells = 0, late_cells = 0, refused_cells = 0;
  std::vector<std::vector<int>> late(3);
  for (const auto& r : rows) {
    const long k = std::stol(r[0]);
    for (int i = 1; i <= 3; ++i) {
      const bool heard = r[col(header, "tracker" + std::to_string(i) + "_heard")] == "1";
      const bool is_late = r[col(header, "tracker" + std::to_string(i) + "_late")] == "1";
      late[static_cast<std::size_t>(i - 1)].push_back(is_late ? 1 : 0);
      INFO("step " << k << ", tracker " << i);
      if (!delivered.at(k)[static_cast<std::size_t>(i - 1)]) {
        ++cut;
        REQUIRE_FALSE(heard);
        REQUIRE_FALSE(is_late);
        continue;
      }
      REQUIRE_FALSE((heard && is_late));
      heard_cells += heard ? 1 : 0;
      late_cells += is_late ? 1 : 0;
      refused_cells += !heard && !is_late ? 1 : 0;
    }
  }
  CHECK(cut > 30);          // the radio did cut links
  CHECK(heard_cells > 100);  // (under load more come late: the partition above is the claim)
  // A delivered sample neither heard nor late was here in time and refused by the filters.
  std::istringstream verdicts(slurp(dir / "out" / "relay_samples.csv"));
  long rejected = 0;
  for (std::string line; std::getline(verdicts, line);) {
    const auto f = split_csv(line);
    if (f.size() == 3 && f[1].rfind("rejected", 0) == 0) rejected += std::stol(f[2]);
  }
  CHECK(refused_cells <= rejected);
  // The freeze: every step tracker 2 skipped that the radio delivered is late.
  const std::string tlog = s.by_name["tracker2"]->log();
  long skipped_delivered = 0;
  for (auto rj = tlog.find("rejoined at step "); rj != std::string::npos; rj = tlog.find("rejoined at step ", rj + 1)) {
    long to = 0, n = 0;
    REQUIRE(std::sscanf(tlog.c_str() + rj, "rejoined at step %ld (%ld steps", &to, &n) == 2);
    for (long k = to - n; k < to; ++k) {
      INFO("skipped step " << k);
      if (!delivered.at(k)[1]) continue;
      ++skipped_delivered;
      REQUIRE(late[1][static_cast<std::size_t>(k)] == 1);
    }
  }
  REQUIRE(skipped_delivered > 5);
  CHECK(late_cells >= skipped_delivered);
}

// A survivor that reconnects (issue #35, item 5): relay 1's process kills itself as
// step 300's tick arrives (SIGKILL, no restart). Relay 2 plans without it at once, so
// from step 300 on it flies what one relay flies from its state, filters and samples in
// flight (sim::run_alone_from, the reference); the connected steps after the death
// must be within 5 % of the reference's, and its flight is the in-process run with
// relay 1 dead at 300 (every column but the completeness marks).
TEST_CASE("two relays in lockstep, relay 1 dies at step 300: the survivor reconnects the network, within 5 % of one relay from its state",
          "[services][lockstep][fleet][handover]") {
  const auto dir = fresh_dir("relays-handover");
  const std::string m = relays_mission(dir, domain::relay_handover, 800, 2, 4, 20);
  Process launch({bin("uavrelay-launch"), m, "--no-plots", "--no-restart", "--child-args", "relay1=--die-at-step 300"},
                 (dir / "launch.log").string());
  REQUIRE(launch.wait(240) == 3);  // completed, with incomplete steps (relay 1's state is missing from 300 on)
  INFO(launch.log());
  REQUIRE_THAT(launch.log(), Contains("relay2   | info:"));
  const fs::path trace = dir / "out" / "traces" / "4_20_bridge_F2_K2.csv";
  REQUIRE(count_lines(trace) == 801);
  // The in-process run with relay 1 dead at 300, and the reference.
  const auto mc = config::load_mission(m);
  auto trajs = config::build_trajectories(mc.scenario);
  std::size_t ordinal = 0;
  while (trajs[ordinal].name != mc.scenario_id) ++ordinal;
  auto settings = config::run_settings(mc, trajs[ordinal].step_s, ordinal);
  settings.fleet.dies_at_step = {{1, 300}};
  const auto engine = sim::run_online(trajs[ordinal], settings);
  const auto reference = sim::run_alone_from(trajs[ordinal], settings, 1, 300);
  const auto header = rows_header(trace);
  const auto rows = rows_of(trace);
  const std::size_t missing = col(header, "missing"), complete = col(header, "complete");
  long survivor_connected = 0, reference_connected = 0, engine_connected = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    INFO("step " << k);
    REQUIRE(rows[k][col(header, "relay_alive")] == (k < 300 ? "1" : "0"));
    std::ostringstream line;
    sim::TraceRow expected = engine.rows[k];
    sim::write_trace_row(line, expected);
    auto fields = split_csv(line.str().substr(0, line.str().find_last_not_of('\n') + 1));
    auto got = rows[k];
    got[missing] = fields[missing] = got[complete] = fields[complete] = "";  // (the recorder marks relay 1's state missing; the engine knows it is dead)
    REQUIRE(got == fields);
    if (k >= 300) {
      survivor_connected += rows[k][col(header, "graph_connected")] == "1" ? 1 : 0;
      engine_connected += engine.rows[k].score.graph_connected ? 1 : 0;
      reference_connected += reference.rows[k - 300].score.graph_connected ? 1 : 0;
    }
  }
  INFO("connected after the death: survivor " << survivor_connected << ", reference " << reference_connected);
  REQUIRE(reference_connected > 50);  // the network comes back after the death
  REQUIRE(std::abs(survivor_connected - reference_connected) <= reference_connected / 20);
  REQUIRE(engine_connected == survivor_connected);
}

// Two relays under the simulated radio (issue #35, item 3): the radio process follows
// both relays' states and decides for both at once (relays forward over relay-relay
// links), each relay reads its own decisions (rt/sim/radio/relay<k>), and the lockstep
// trace is the in-process one byte for byte.
TEST_CASE("two relays in lockstep under the disk radio: one decision topic per relay, the trace is the in-process one byte for byte",
          "[services][lockstep][radio][fleet]") {
  const auto dir = fresh_dir("relays-radio");
  const auto scenario =
      wandering_scenario(dir, 5, "  radio:\n    model: disk\n    link_loss: 0.1\n    per_hop_delay_steps: 1\n");
  const auto m = wandering_mission(dir, scenario, "bridge", 300, domain::two_relays_radio, "  relays: 2\n");
  Process launch({bin("uavrelay-launch"), m, "--no-plots", "--mcap"}, (dir / "launch.log").string());
  REQUIRE(launch.wait(240) == 0);
  INFO(launch.log());
  REQUIRE_THAT(launch.log(), Contains("relay1   | info: complete at step 299"));
  REQUIRE_THAT(launch.log(), Contains("relay2   | info: complete at step 299"));
  const std::string mcap = slurp(dir / "out" / "mission.mcap");
  REQUIRE(mcap.find("/sim/radio/relay1") != std::string::npos);
  REQUIRE(mcap.find("/sim/radio/relay2") != std::string::npos);
  const fs::path trace = dir / "out" / "traces" / "3_5_bridge_F2_disk_K2.csv";  // radio and K in the name, as experiments
  REQUIRE(fs::exists(trace));
  REQUIRE(slurp(trace) == in_process_trace(m));
  // The radio did something to each relay, and not the same thing.
  const auto header = rows_header(trace);
  long unheard_1 = 0, unheard_2 = 0, differ = 0;
  for (const auto& r : rows_of(trace)) {
    for (int i = 1; i <= 3; ++i) {
      const bool one = r[col(header, "tracker" + std::to_string(i) + "_heard")] == "1";
      const bool two = r[col(header, "relay2_tracker" + std::to_string(i) + "_heard")] == "1";
      unheard_1 += one ? 0 : 1;
      unheard_2 += two ? 0 : 1;
      differ += one != two ? 1 : 0;
    }
  }
  CHECK(unheard_1 > 10);
  CHECK(unheard_2 > 10);
  CHECK(differ > 10);
}

// Relay 1 of two dies under the radio (unplanned, as a mission knows no death in
// advance): the radio decides from its last state, counted, but stops waiting for it
// once its state writer is gone, so the mission flies on at its pace (not the radio's
// 3 s wait at every later step) and ends with status 3.
TEST_CASE("two relays under the disk radio, relay 1 dies: the radio stops waiting for it, the survivor flies on, status 3",
          "[services][lockstep][radio][fleet]") {
  const auto dir = fresh_dir("relays-radio-death");
  const auto scenario = wandering_scenario(dir, 5, "  radio:\n    model: disk\n");
  const auto m = wandering_mission(dir, scenario, "bridge", 400, domain::relay_radio_handover, "  relays: 2\n");
  Process launch({bin("uavrelay-launch"), m, "--no-plots", "--no-restart", "--child-args", "relay1=--die-at-step 100"},
                 (dir / "launch.log").string());
  REQUIRE(launch.wait(240) == 3);
  INFO(launch.log());
  REQUIRE_THAT(launch.log(), Contains("relay2   | info: completed with incomplete steps at step 399"));
  // The radio decided from relay 1's last state after the death (not the run's radio:
  // it says how many steps), and waited its wait only until the writer was gone.
  const std::string log = launch.log();
  const auto at = log.find("steps decided from an older relay state");
  REQUIRE(at != std::string::npos);
  const auto line_start = log.rfind('\n', at) + 1;
  const std::string line = log.substr(line_start, at - line_start);
  INFO(line);
  const auto n = std::stol(line.substr(line.rfind(' ', line.size() - 2) + 1));
  CHECK(n == 299);  // steps 101..399: relay 1's state of 99 was its last (step 100 is decided from it)
  const fs::path trace = dir / "out" / "traces" / "3_5_bridge_F2_disk_K2.csv";
  REQUIRE(count_lines(trace) == 401);
}

// The radio decides step k from the relay's state of step k - 1. A relay frozen before
// the first tick never publishes one: the radio cannot decide, and that is an abort
// (status 4, named), not an internal failure (1). Deterministic: the mission waits for
// START (start: command) until the relay is frozen.
TEST_CASE("lockstep radio: a radio that never hears a relay state aborts (status 4), naming the topic", "[services][radio]") {
  const auto dir = fresh_dir("radio-no-relay");
  const auto scenario = wandering_scenario(dir, 5, "  radio:\n    model: disk\n    link_loss: 0.05\n");
  const auto m = (dir / "mission.yaml").string();
  std::ofstream(m) << "mission:\n  scenario_file: " << scenario.string() << "\n  scenario: \"3\"\n  range_km: 5\n"
                   << "  algorithm: regain\n  horizon: 2\n  seed: 1\n  steps: 100\n  domain_id: " << domain::radio_without_relay_state
                   << "\n  lease_s: 1.0\n  start: command\n  out: " << (dir / "out").string() << "\n";
  Swarm s{m, dir, {}, {}};
  s.all_but_clock();
  s.start("radio", {bin("uavrelay-radio"), "--config", m});
  Process& clock = s.clock();
  REQUIRE(eventually([&] { return clock.log().find("waiting for a START command") != std::string::npos; }, 60));
  s.by_name["relay"]->signal(SIGSTOP);
  // The frozen relay cannot hear the START (uavrelay-ctl, started after the freeze, never
  // discovers it): the command goes to the other six and ctl says so, status 3.
  REQUIRE(ctl(m, {"start"}, dir / "start.log") == 3);
  REQUIRE_THAT(slurp(dir / "start.log"), Contains("START sent to 6 process(es), all acknowledged"));
  REQUIRE_THAT(slurp(dir / "start.log"), Contains("only 6 of the mission's 7 processes listened within 5 s"));
  const int radio_rc = s.by_name["radio"]->wait(120);
  INFO(s.by_name["radio"]->log());
  REQUIRE(radio_rc == 4);
  REQUIRE_THAT(s.by_name["radio"]->log(), Contains("step 1: no relay state heard at all within 3 s (rt/relay/state): aborting"));
  REQUIRE_THAT(s.by_name["radio"]->log(), Contains("aborted at step 1"));
  s.by_name["relay"]->signal(SIGCONT);
}

TEST_CASE("real time records every step, also when a tracker is frozen and resumes", "[services][realtime]") {
  const auto dir = fresh_dir("realtime");
  // 300 steps at x40: 50 ms per step, 15 s.
  Swarm s{mission_yaml(dir, domain::realtime_frozen_tracker, 300, "  time: realtime\n  time_scale: 40\n"), dir, {}, {}};
  s.all_but_clock();
  Process& clock = s.clock();
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  REQUIRE(eventually([&] { return count_lines(trace) > 60; }, 60));
  // Frozen until the clock says it went on without it (3 leases of silence: the
  // README's rule), whatever the machine's load, then thawed.
  s.by_name["tracker2"]->signal(SIGSTOP);
  const bool declared = eventually([&] { return clock.log().find("tracker2 silent for 3.0 s") != std::string::npos; }, 60);
  s.by_name["tracker2"]->signal(SIGCONT);
  REQUIRE(declared);
  // The clock ticked on, and says at the end that it went on without tracker 2.
  REQUIRE(clock.wait(240) == 3);
  REQUIRE_THAT(clock.log(), Contains("going on without it"));
  REQUIRE_THAT(clock.log(), Contains("went on without tracker2 at some steps"));
  REQUIRE_THAT(clock.log(), Contains("tracker2 is back"));
  // The recorder marked the rows without tracker 2's truth (its topic silent for more
  // than the recorder's wait of one lease): incomplete, status 3.
  const int rc = s.by_name["recorder"]->wait(60);
  REQUIRE(rc == 3);
  INFO(s.by_name["tracker2"]->log());
  // It rejoined and flew to the end, and says that it skipped the steps it was frozen for.
  REQUIRE(s.by_name["tracker2"]->wait(60) == 3);
  REQUIRE_THAT(s.by_name["tracker2"]->log(), Contains("rejoined at step"));
  REQUIRE_THAT(s.by_name["tracker2"]->log(), Contains("steps were skipped by this process"));
  const auto rows = rows_of(trace);
  REQUIRE(rows.size() == 300);  // every step, step 0 included, in order
  for (std::size_t k = 0; k < rows.size(); ++k) REQUIRE(std::stol(rows[k][0]) == static_cast<long>(k));
  const auto header = rows_header(trace);
  // The freeze, from tracker 2's own log: the steps it never saw ("rejoined at step
  // T (N steps were flown without this process)": steps T - N .. T - 1; after a
  // freeze the clock's short history can make that a few gaps). They add up to what it
  // reports as skipped (3 s at x40 = 60 steps; at least 20 even if the clock lagged),
  // each is a row without its telemetry, recorded as an event, and afterwards a sample
  // from after the freeze is fused again (the age of the newest fused sample is
  // shorter than the time since the last gap began). On a loaded machine a real-time
  // sample can miss its own step and be fused one step later, so "heard" alone may
  // stay 0 afterwards.
  const std::string tlog = s.by_name["tracker2"]->log();
  long skipped = 0, last_from = -1;
  const std::size_t heard_col = col(header, "tracker2_heard"), age_col = col(header, "tracker2_age_s");
  for (auto rj = tlog.find("rejoined at step "); rj != std::string::npos; rj = tlog.find("rejoined at step ", rj + 1)) {
    long to = 0, n = 0;
    REQUIRE(std::sscanf(tlog.c_str() + rj, "rejoined at step %ld (%ld steps", &to, &n) == 2);
    for (long k = to - n; k < to; ++k) REQUIRE(rows[static_cast<std::size_t>(k)][heard_col] == "0");
    skipped += n;
    last_from = to - n;
  }
  REQUIRE(skipped >= 20);
  REQUIRE_THAT(tlog, Contains(std::to_string(skipped) + " steps were skipped by this process"));
  bool fused_again = false;
  for (std::size_t k = static_cast<std::size_t>(last_from); k < rows.size(); ++k) {
    const double age = std::stod(rows[k][age_col]);  // nan compares false
    fused_again = fused_again || age < 2.0 * static_cast<double>(static_cast<long>(k) - last_from + 1);
  }
  REQUIRE(fused_again);
  REQUIRE(summary_of(dir / "out").totals.incomplete_steps > 0);
}

TEST_CASE("real time: the clock aborts (status 4) when the recorder dies, naming it", "[services][realtime]") {
  const auto dir = fresh_dir("realtime-recorder");
  Swarm s{mission_yaml(dir, domain::realtime_dead_recorder, 3000, "  time: realtime\n  time_scale: 40\n"), dir, {}, {}};
  s.all_but_clock();
  Process& clock = s.clock();
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  REQUIRE(eventually([&] { return count_lines(trace) > 20; }, 60));
  s.by_name["recorder"]->signal(SIGKILL);
  REQUIRE(s.by_name["recorder"]->wait(10) == 128 + SIGKILL);
  REQUIRE(clock.wait(120) == 4);  // 6 leases of its silence, long before the 75 s of the mission
  INFO(clock.log());
  REQUIRE_THAT(clock.log(), Contains("recorder silent for"));
  REQUIRE_THAT(clock.log(), Contains("recorder lost at step"));
  REQUIRE_THAT(clock.log(), Contains("nothing would be recorded; aborting"));
}

namespace {
// Two network namespaces joined by a veth pair (10.77.x.1 <-> 10.77.x.2), each with
// loopback up and a multicast route for DDS discovery; removed on destruction.
struct NamespacePair {
  std::string a, b;
  bool ok = false;
  explicit NamespacePair(int tag) {
    a = "uvr" + std::to_string(tag) + "a";
    b = "uvr" + std::to_string(tag) + "b";
    const std::string net = "10.77." + std::to_string(tag % 250);
    const std::string va = "va" + std::to_string(tag), vb = "vb" + std::to_string(tag);
    const std::vector<std::string> cmds{
        "ip netns add " + a, "ip netns add " + b, "ip link add " + va + " type veth peer name " + vb,
        "ip link set " + va + " netns " + a, "ip link set " + vb + " netns " + b,
        "ip -n " + a + " addr add " + net + ".1/24 dev " + va, "ip -n " + b + " addr add " + net + ".2/24 dev " + vb,
        "ip -n " + a + " link set lo up", "ip -n " + b + " link set lo up", "ip -n " + a + " link set " + va + " up",
        "ip -n " + b + " link set " + vb + " up", "ip -n " + a + " route add 224.0.0.0/4 dev " + va,
        "ip -n " + b + " route add 224.0.0.0/4 dev " + vb};
    ok = true;
    for (const auto& c : cmds) ok = ok && std::system((c + " 2>/dev/null").c_str()) == 0;
  }
  ~NamespacePair() {
    (void)std::system(("ip netns del " + a + " 2>/dev/null").c_str());  // deletes the veth pair too
    (void)std::system(("ip netns del " + b + " 2>/dev/null").c_str());
  }
};
}  // namespace

TEST_CASE("two hosts: trackers and relay in separate network namespaces, same trace", "[services][multihost]") {
  if (geteuid() != 0 || std::system("command -v ip > /dev/null") != 0) {
    UAVRELAY_SKIP("needs root and iproute2 to create network namespaces");
  }
  const auto dir = fresh_dir("multihost");
  const std::string m = mission_yaml(dir, domain::two_hosts, 300);
  const NamespacePair ns(static_cast<int>(getpid() % 200) + 10);
  REQUIRE(ns.ok);
  // "Host" a flies the trackers; "host" b runs the relay, the recorder and the clock.
  // Nothing is shared but the veth link: discovery by UDP multicast, data by UDP.
  std::vector<std::unique_ptr<Process>> procs;
  const auto in = [&](const std::string& netns, std::vector<std::string> argv, const std::string& log) {
    argv.insert(argv.begin(), {"/sbin/ip", "netns", "exec", netns});
    procs.push_back(std::make_unique<Process>(argv, (dir / log).string()));
    return procs.back().get();
  };
  for (int id = 1; id <= 3; ++id) {
    in(ns.a, {bin("uavrelay-tracker"), "--id", std::to_string(id), "--config", m}, "tracker" + std::to_string(id) + ".log");
  }
  in(ns.b, {bin("uavrelay-relay"), "--config", m}, "relay.log");
  Process* recorder = in(ns.b, {bin("uavrelay-recorder"), "--config", m}, "recorder.log");
  Process* clock = in(ns.b, {bin("uavrelay-clock"), "--config", m, "--startup-timeout-s", "30"}, "clock.log");
  REQUIRE(clock->wait(90) == 0);
  REQUIRE(recorder->wait(30) == 0);
  INFO(clock->log());
  REQUIRE(slurp(dir / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(m));
}

namespace {
// One "host" network namespace per process, all on one bridge (in a switch namespace of
// its own), 10.78.<tag>.<i>/24, with a default route so multicast is sent (and seen by
// nft), and an nft table that drops every IPv4 multicast packet in and out, counting
// them. Everything is removed on destruction.
struct Hub {
  std::string tag, sw;
  std::vector<std::string> hosts, addresses;
  bool ok = true;
  Hub(int t, int n) : tag(std::to_string(t)), sw("uvs" + tag) {
    run("ip netns add " + sw);
    run("ip -n " + sw + " link add br0 type bridge");
    run("ip -n " + sw + " link set br0 up");
    for (int i = 1; i <= n; ++i) {
      const std::string h = "uvh" + tag + "_" + std::to_string(i), a = "10.78." + std::to_string(t % 250) + "." + std::to_string(i);
      const std::string inner = "uvi" + tag + "_" + std::to_string(i), outer = "uvo" + tag + "_" + std::to_string(i);
      run("ip netns add " + h);
      run("ip link add " + inner + " netns " + h + " type veth peer name " + outer + " netns " + sw);
      run("ip -n " + sw + " link set " + outer + " master br0 up");
      run("ip -n " + h + " addr add " + a + "/24 dev " + inner);
      run("ip -n " + h + " link set lo up");
      run("ip -n " + h + " link set " + inner + " up");
      run("ip -n " + h + " route add default dev " + inner);
      run("ip netns exec " + h + " nft -f - <<'EOF'\n"
          "table ip uavrelay_test {\n"
          "  chain out { type filter hook output priority 0; ip daddr 224.0.0.0/4 counter drop; }\n"
          "  chain in { type filter hook input priority 0; ip daddr 224.0.0.0/4 counter drop; }\n"
          "}\nEOF");
      hosts.push_back(h);
      addresses.push_back(a);
    }
  }
  ~Hub() {
    for (const auto& h : hosts) (void)std::system(("ip netns del " + h + " 2>/dev/null").c_str());
    (void)std::system(("ip netns del " + sw + " 2>/dev/null").c_str());
  }
  void run(const std::string& cmd) {
    if (ok && std::system(("bash -c \"" + escape(cmd) + "\" > /dev/null 2>&1").c_str()) != 0) {
      ok = false;
      failed = cmd;
    }
  }
  static std::string escape(const std::string& c) {
    std::string o;
    for (char ch : c) {
      if (ch == '"' || ch == '\\' || ch == '$' || ch == '`') o += '\\';
      o += ch;
    }
    return o;
  }
  /// Multicast packets nft dropped in host i (0-based), both directions.
  long dropped(std::size_t i) const { return packets_counted(hosts[i], "uavrelay_test"); }
  /// The sum of the counters of nft table `table` in namespace `netns`.
  static long packets_counted(const std::string& netns, const std::string& table) {
    const std::string f = (fs::temp_directory_path() / ("uvr-nft-" + netns + ".txt")).string();
    (void)std::system(("ip netns exec " + netns + " nft list table ip " + table + " > " + f + " 2>&1").c_str());
    std::istringstream in(slurp(f));
    fs::remove(f);
    long n = 0;
    for (std::string w; in >> w;) {
      if (w == "packets" && in >> w) n += std::stol(w);
    }
    return n;
  }
  std::string failed;
};

bool can_make_namespaces() {
  return geteuid() == 0 && std::system("command -v ip > /dev/null && command -v nft > /dev/null") == 0;
}

// Six hosts on one switch; the test is skipped (UAVRELAY_SKIP) without root, iproute2
// and nft.
constexpr const char* kNeedsNamespaces = "needs root, iproute2 and nft to create network namespaces";
std::unique_ptr<Hub> six_hosts() {
  auto hub = std::make_unique<Hub>(static_cast<int>(getpid() % 200) + 20, 6);
  INFO("setup failed at: " << hub->failed);
  REQUIRE(hub->ok);
  return hub;
}

// The mission's six processes, each in its own host namespace of `hub`: clock and
// (when given) the discovery server in host 1, recorder 2, relay 3, trackers 4..6.
struct SpreadMission {
  std::vector<std::unique_ptr<Process>> procs;
  Process* clock = nullptr;
  Process* recorder = nullptr;
  void start(const Hub& hub, const fs::path& dir, const std::string& mission, const std::vector<std::string>& discovery,
             bool with_server, const std::string& clock_timeout_s) {
    const auto in = [&](std::size_t host, std::vector<std::string> argv, const std::string& log) {
      argv.insert(argv.begin(), {"/sbin/ip", "netns", "exec", hub.hosts[host]});
      procs.push_back(std::make_unique<Process>(argv, (dir / log).string()));
      return procs.back().get();
    };
    const auto with = [&](std::vector<std::string> argv) {
      argv.insert(argv.end(), discovery.begin(), discovery.end());
      return argv;
    };
    if (with_server) in(0, {"fast-discovery-server", "-i", "0", "-l", hub.addresses[0], "-p", "11811"}, "server.log");
    recorder = in(1, with({bin("uavrelay-recorder"), "--config", mission}), "recorder.log");
    in(2, with({bin("uavrelay-relay"), "--config", mission}), "relay.log");
    for (int id = 1; id <= 3; ++id) {
      in(static_cast<std::size_t>(2 + id), with({bin("uavrelay-tracker"), "--id", std::to_string(id), "--config", mission}),
         "tracker" + std::to_string(id) + ".log");
    }
    clock = in(0, with({bin("uavrelay-clock"), "--config", mission, "--startup-timeout-s", clock_timeout_s}), "clock.log");
  }
};
}  // namespace

TEST_CASE("no multicast: six hosts on one switch, multicast dropped by nft, a discovery server or unicast peers "
          "give the in-process trace, multicast discovery finds nobody",
          "[services][multihost][discovery]") {
  if (!can_make_namespaces()) UAVRELAY_SKIP(kNeedsNamespaces);
  const auto hubp = six_hosts();
  const Hub& hub = *hubp;
  SECTION("multicast discovery (the control): nobody is found, nft drops the announcements") {
    const auto dir = fresh_dir("nomcast-control");
    const std::string m = mission_yaml(dir, domain::six_hosts_multicast, 50);
    SpreadMission s;
    s.start(hub, dir, m, {}, false, "4");
    REQUIRE(s.clock->wait(60) != 0);
    INFO(s.clock->log());
    REQUIRE_THAT(s.clock->log(), Contains("participants not ready"));
    for (std::size_t i = 0; i < 6; ++i) {
      INFO("host " << i + 1);
      REQUIRE(hub.dropped(i) > 0);
    }
  }
  SECTION("a Fast DDS Discovery Server in host 1") {
    const auto dir = fresh_dir("nomcast-server");
    const std::string m = mission_yaml(dir, domain::six_hosts_server, 300);
    SpreadMission s;
    s.start(hub, dir, m, {"--discovery-server", hub.addresses[0] + ":11811"}, true, "30");
    REQUIRE(s.clock->wait(90) == 0);
    REQUIRE(s.recorder->wait(30) == 0);
    INFO(s.clock->log());
    REQUIRE(slurp(dir / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(m));
    REQUIRE_THAT(slurp(dir / "relay.log"), Contains("discovery: server (" + hub.addresses[0] + ":11811), no multicast"));
  }
  SECTION("unicast initial peers: every host's address, no port") {
    const auto dir = fresh_dir("nomcast-peers");
    const std::string m = mission_yaml(dir, domain::six_hosts_peers, 300);
    std::vector<std::string> peers;
    for (const auto& a : hub.addresses) peers.insert(peers.end(), {"--peer", a});
    SpreadMission s;
    s.start(hub, dir, m, peers, false, "30");
    REQUIRE(s.clock->wait(90) == 0);
    REQUIRE(s.recorder->wait(30) == 0);
    INFO(s.clock->log());
    REQUIRE(slurp(dir / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(m));
  }
}

namespace {
// Cuts the relay's host off from tracker hosts with an nft address set (both
// directions), as a radio link going out of range does; the recorder's and the
// clock's hosts keep hearing everyone.
struct LinkCutter {
  const Hub& hub;
  std::size_t relay_host;
  bool ok = true;
  LinkCutter(const Hub& h, std::size_t relay) : hub(h), relay_host(relay) {
    ok = nft("add table ip uvr_cut") && nft("add set ip uvr_cut cut { type ipv4_addr; }") &&
         nft("add chain ip uvr_cut in { type filter hook input priority 0; }") &&
         nft("add chain ip uvr_cut out { type filter hook output priority 0; }") &&
         nft("add rule ip uvr_cut in ip saddr @cut counter drop") && nft("add rule ip uvr_cut out ip daddr @cut counter drop");
  }
  bool nft(const std::string& args) const {
    return std::system(("ip netns exec " + hub.hosts[relay_host] + " nft '" + args + "' > /dev/null 2>&1").c_str()) == 0;
  }
  bool cut(const std::string& address, bool on) const {
    return nft(std::string(on ? "add" : "delete") + " element ip uvr_cut cut { " + address + " }");
  }
  /// Packets the relay's host dropped (both directions).
  long dropped() const { return Hub::packets_counted(hub.hosts[relay_host], "uvr_cut"); }
};

// The newest complete row of a trace being written (empty when there is none yet).
std::vector<std::string> last_row(const fs::path& trace) {
  const std::string text = slurp(trace);
  const auto end = text.rfind('\n');
  if (end == std::string::npos || end == 0) return {};
  const auto begin = text.rfind('\n', end - 1);
  if (begin == std::string::npos) return {};  // only the header
  return split_csv(text.substr(begin + 1, end - begin - 1));
}
}  // namespace

// Real time over a real (namespaced) network whose links follow the true positions:
// the recorder's trace gives the relay's and the trackers' true positions step by step;
// a tracker with no path of links within R to the relay (the disk graph, trackers
// forwarding: libs/radio's disk model) is cut off from the relay's host by nft until
// it has one again. What docs/architecture.md ("Links cut in real time") says happens:
// the relay loses the tracker at the first step it misses (after the step's wait),
// flies on its prediction, is not held up by it, and hears it again once the link is
// back; the recording (its host hears everyone) stays complete.
TEST_CASE("real time, links cut by nft between namespaces as the true positions say: lost, predicted, back, and the mission "
          "completes",
          "[services][multihost][realtime][.linkcut]") {
  if (!can_make_namespaces()) UAVRELAY_SKIP(kNeedsNamespaces);
  const auto hubp = six_hosts();
  const Hub& hub = *hubp;
  const LinkCutter cutter(hub, 2);  // the relay's host (SpreadMission)
  REQUIRE(cutter.ok);
  const auto dir = fresh_dir("linkcut");
  const auto scenario = wandering_scenario(dir, 3, "");
  // 260 steps at x20: 100 ms per step, 26 s. At R = 3 km scenario 5's trackers leave
  // the relay's network and come back (in process: trackers 1 and 3 at steps 60-105).
  const auto m = (dir / "mission.yaml").string();
  std::ofstream(m) << "mission:\n  scenario_file: " << scenario.string() << "\n  scenario: \"5\"\n  range_km: 3\n"
                   << "  algorithm: regain\n  horizon: 2\n  seed: 1\n  steps: 260\n  domain_id: " << domain::realtime_link_cut << "\n  lease_s: 1.0\n"
                   << "  time: realtime\n  time_scale: 20\n  out: " << (dir / "out").string() << "\n";
  std::vector<std::string> peers;
  for (const auto& a : hub.addresses) peers.insert(peers.end(), {"--peer", a});
  SpreadMission s;
  s.start(hub, dir, m, peers, false, "30");
  const fs::path trace = dir / "out" / "traces" / "5_3_regain_F2.csv";
  // The links, from the newest recorded row, until the clock is done.
  radio::RadioSettings rs;
  rs.kind = radio::RadioKind::kDisk;
  rs.range_m = 3000.0;
  const radio::Radio disk(rs);
  struct Cut {
    int tracker;
    long from_step, to_step;  // recorded step when cut / restored (-1: still cut at the end)
  };
  std::vector<Cut> cuts;
  std::map<int, std::size_t> open;  // tracker -> index into cuts
  bool cut_ok = true;
  long last_step = -1;
  while (s.clock->running()) {
    const auto row = last_row(trace);
    if (row.size() > 20 && std::stol(row[0]) != last_step) {
      last_step = std::stol(row[0]);
      const radio::Vec2 relay(std::stod(row[2]), std::stod(row[3]));
      std::vector<radio::Vec2> trackers;
      for (int i = 0; i < 3; ++i) {
        trackers.emplace_back(std::stod(row[static_cast<std::size_t>(6 + 4 * i)]), std::stod(row[static_cast<std::size_t>(7 + 4 * i)]));
      }
      const auto d = disk.deliver(last_step, relay, trackers);
      for (int i = 0; i < 3; ++i) {
        const int id = i + 1;
        const bool reachable = d[static_cast<std::size_t>(i)].delivered;
        if (!reachable && open.count(id) == 0) {
          cut_ok = cutter.cut(hub.addresses[static_cast<std::size_t>(3 + i)], true) && cut_ok;
          open[id] = cuts.size();
          cuts.push_back({id, last_step, -1});
        } else if (reachable && open.count(id) != 0) {
          cut_ok = cutter.cut(hub.addresses[static_cast<std::size_t>(3 + i)], false) && cut_ok;
          cuts[open[id]].to_step = last_step;
          open.erase(id);
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(cut_ok);
  REQUIRE(s.clock->wait(60) == 0);
  REQUIRE(s.recorder->wait(60) == 0);  // its host heard everyone: complete
  for (auto& p : s.procs) {
    const int rc = p->wait(60);
    REQUIRE(rc == follower_status_for(p->log()));  // a tracker may skip a step on a loaded machine (3, said); lost is not a failure
  }
  std::ostringstream said;
  for (const auto& c : cuts) said << "tracker " << c.tracker << ": steps " << c.from_step << " .. " << c.to_step << "\n";
  const std::string relay_log = slurp(dir / "relay.log");
  INFO("cuts (recorded step at cut / restore):\n" << said.str() << "relay log:\n" << relay_log);
  REQUIRE(cutter.dropped() > 0);
  const auto rows = rows_of(trace);
  REQUIRE(rows.size() == 260);
  const auto header = rows_header(trace);
  // At least one long cut that was restored before the end: what the test is about.
  // (A link back for less than 3 s may be cut again before rediscovery: not judged.)
  long restored = 0;
  for (std::size_t ci = 0; ci < cuts.size(); ++ci) {
    const Cut& c = cuts[ci];
    long up_until = 260;
    for (std::size_t later = ci + 1; later < cuts.size(); ++later) {
      if (cuts[later].tracker == c.tracker) {
        up_until = cuts[later].from_step;
        break;
      }
    }
    if (c.to_step < 0 || c.to_step - c.from_step < 30 || up_until - c.to_step < 30) continue;
    ++restored;
    const std::string t = "tracker" + std::to_string(c.tracker);
    const std::size_t heard = col(header, t + "_heard"), age = col(header, t + "_age_s");
    // Cut: from a few steps after the cut was applied (the recorder writes behind the
    // relay) to the restore, nothing of this tracker is heard and its newest sample ages.
    for (long k = c.from_step + 10; k < c.to_step; ++k) {
      INFO(t << " step " << k);
      REQUIRE(rows[static_cast<std::size_t>(k)][heard] == "0");
    }
    REQUIRE(std::stod(rows[static_cast<std::size_t>(c.to_step - 1)][age]) >= 2.0 * static_cast<double>(c.to_step - c.from_step - 12));
    // Back: heard again after the link returns (rediscovery takes about a second).
    bool back = false;
    for (long k = c.to_step; k < up_until && !back; ++k) back = rows[static_cast<std::size_t>(k)][heard] == "1";
    REQUIRE(back);
    REQUIRE_THAT(relay_log, Contains("tracker " + std::to_string(c.tracker) + " silent for"));
    REQUIRE_THAT(relay_log, Contains("tracker " + std::to_string(c.tracker) + " is back"));
  }
  REQUIRE(restored >= 1);
}

namespace {
// relay_samples.csv as (uav_id, verdict) -> count.
std::map<std::pair<int, std::string>, long> verdicts(const fs::path& file) {
  std::map<std::pair<int, std::string>, long> out;
  std::ifstream f(file);
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    const auto v = split_csv(line);
    if (v.size() == 3) out[{std::stoi(v[0]), v[1]}] += std::stol(v[2]);
  }
  return out;
}
}  // namespace

TEST_CASE("real time across hosts: wall clocks an hour apart change nothing (mission time in messages)",
          "[services][realtime][clock-offset]") {
  if (std::system("command -v faketime > /dev/null") != 0) {
    UAVRELAY_SKIP("faketime is not installed (scripts/bootstrap installs it)");
  }
  const auto dir = fresh_dir("clock-offset");
  // 200 steps at x40: 50 ms per step. Tracker 2's host is an hour ahead, the relay's
  // half an hour behind (CLOCK_REALTIME only, as an unsynchronised host; their
  // monotonic clocks, which time leases and waits, are their own anyway).
  Swarm s{mission_yaml(dir, domain::realtime_clock_offset, 200, "  time: realtime\n  time_scale: 40\n"), dir, {}, {}};
  const auto skewed = [&](const std::string& offset, std::vector<std::string> argv) {
    // ASan must come first among preloaded libraries; faketime is preloaded before it.
    argv.insert(argv.begin(), {"/usr/bin/env", "FAKETIME_DONT_FAKE_MONOTONIC=1",
                               "ASAN_OPTIONS=new_delete_type_mismatch=0:verify_asan_link_order=0", "faketime", "-f", offset});
    return argv;
  };
  s.start("recorder", {bin("uavrelay-recorder"), "--config", s.mission});
  s.start("relay", skewed("-30m", {bin("uavrelay-relay"), "--config", s.mission}));
  s.tracker(1);
  s.start("tracker2", skewed("+1h", {bin("uavrelay-tracker"), "--id", "2", "--config", s.mission}));
  s.tracker(3);
  Process& clock = s.clock();
  REQUIRE(clock.wait(240) == 0);
  REQUIRE(s.by_name["recorder"]->wait(60) == recorder_status_for(dir / "out" / "traces" / "1_100_hybrid_F4.csv", s.by_name["recorder"]->log()));
  for (const char* p : {"relay", "tracker1", "tracker2", "tracker3"}) {
    INFO(p << ": " << s.by_name[p]->log());
    REQUIRE(s.by_name[p]->wait(60) == follower_status_for(s.by_name[p]->log()));
  }
  const auto rows = rows_of(dir / "out" / "traces" / "1_100_hybrid_F4.csv");
  REQUIRE(rows.size() == 200);
  // Nothing refused for its stamp, and the skewed tracker is fused like the others: in
  // real time a sample can miss its step on a loaded machine, so compare with tracker 1.
  const auto v = verdicts(dir / "out" / "relay_samples.csv");
  INFO(slurp(dir / "out" / "relay_samples.csv"));
  for (int id = 1; id <= 3; ++id) {
    REQUIRE(v.count({id, "rejected_future_stamp"}) == 0);
    REQUIRE(v.count({id, "rejected_out_of_order"}) == 0);
  }
  const auto fused = [&](int id) { return v.count({id, "fused"}) ? v.at({id, "fused"}) : 0L; };
  REQUIRE(fused(1) >= 150);
  REQUIRE(fused(2) >= fused(1) - 20);
}

namespace {
// `uavrelay-ctl ARGS --config MISSION`, its output in `log`; returns its exit status.
int ctl(const std::string& mission, std::vector<std::string> args, const fs::path& log) {
  std::vector<std::string> argv{bin("uavrelay-ctl"), "--config", mission};
  argv.insert(argv.end(), args.begin(), args.end());
  Process p(argv, log.string());
  return p.wait(120);
}
}  // namespace

TEST_CASE("fleet control by topic: every process's health, STOP ends the mission early with the in-process prefix",
          "[services][fleet]") {
  const auto dir = fresh_dir("fleet-stop");
  Swarm s{mission_yaml(dir, domain::fleet_stop, 3000), dir, {}, {}};
  Process& clock = s.paced();  // 100 steps/s: 30 s if nobody stops it
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  REQUIRE(eventually([&] { return count_lines(trace) > 50; }, 60));
  // Health: all six processes, running, with their pid and a step.
  REQUIRE(ctl(s.mission, {"status", "--csv"}, dir / "status.csv") == 0);
  const std::string status = slurp(dir / "status.csv");
  INFO(status);
  for (const std::string p : {"clock", "recorder", "relay", "tracker1", "tracker2", "tracker3"}) {
    const auto at = status.find("\n" + p + ",");
    REQUIRE(at != std::string::npos);
    const auto fields = split_csv(status.substr(at + 1, status.find('\n', at + 1) - at - 1));
    REQUIRE(fields.size() == 8);
    REQUIRE(fields[3] == "running");
    REQUIRE(std::stol(fields[4]) >= 0);
    if (p != "clock") REQUIRE(std::stol(fields[2]) == s.by_name[p]->pid());
  }
  REQUIRE(ctl(s.mission, {"stop", "--reason", "test over"}, dir / "stop.log") == 0);
  REQUIRE_THAT(slurp(dir / "stop.log"), Contains("STOP sent to 6 process(es), all acknowledged"));
  REQUIRE(clock.wait(60) == 0);
  // The clock acts on the STOP: its step is the last. The others end there normally;
  // one may end before the command itself reaches it (the clock's last tick can come
  // first), so what each must say is where it ended, not that it heard the STOP.
  long last = -1;
  const std::string clog = clock.log();
  REQUIRE_THAT(clog, Contains("STOP command from uavrelay-ctl@"));
  const auto at = clog.find("STOP: step ");
  REQUIRE(at != std::string::npos);
  REQUIRE(std::sscanf(clog.c_str() + at, "STOP: step %ld is the last of 3000", &last) == 1);
  for (const char* p : {"recorder", "relay", "tracker1", "tracker2", "tracker3"}) {
    INFO(p << ": " << s.by_name[p]->log());
    REQUIRE(s.by_name[p]->wait(60) == 0);
  }
  for (const char* p : {"tracker1", "tracker2", "tracker3"}) REQUIRE_THAT(s.by_name[p]->log(), Contains("done at step " + std::to_string(last)));
  REQUIRE_THAT(s.by_name["relay"]->log(), Contains("complete at step " + std::to_string(last)));
  REQUIRE(last > 50);
  REQUIRE(last < 2999);
  const std::string got = slurp(trace);
  std::istringstream want_lines(in_process_trace(s.mission));
  std::string want, line;
  for (long i = 0; i <= last + 1 && std::getline(want_lines, line); ++i) want += line + "\n";  // header + rows 0..last
  REQUIRE(got == want);
  const auto summary = summary_of(dir / "out");
  REQUIRE(summary.totals.steps == last + 1);
  REQUIRE(summary.status == sim::RunStatus::kPartial);
  REQUIRE_THAT(s.by_name["recorder"]->log(), Contains("stopped early, " + std::to_string(last + 1) + " of 3000 steps"));
  REQUIRE_THAT(s.by_name["recorder"]->log(), !Contains(": complete"));
}

TEST_CASE("fleet control by topic: ABORT stops every process at once with status 4", "[services][fleet]") {
  const auto dir = fresh_dir("fleet-abort");
  Swarm s{mission_yaml(dir, domain::fleet_abort, 3000), dir, {}, {}};
  Process& clock = s.paced();
  REQUIRE(eventually([&] { return count_lines(dir / "out" / "traces" / "1_100_hybrid_F4.csv") > 50; }, 60));
  REQUIRE(ctl(s.mission, {"abort", "--reason", "geofence"}, dir / "abort.log") == 0);
  REQUIRE(clock.wait(30) == 4);
  for (const char* p : {"recorder", "relay", "tracker1", "tracker2", "tracker3"}) {
    INFO(p << ": " << s.by_name[p]->log());
    REQUIRE(s.by_name[p]->wait(30) == 4);
    REQUIRE_THAT(s.by_name[p]->log(), Contains("ABORT command from uavrelay-ctl@"));
    REQUIRE_THAT(s.by_name[p]->log(), Contains("geofence"));
  }
  // What was recorded stays recorded, and says it is partial.
  const auto summary = summary_of(dir / "out");
  REQUIRE(summary.totals.steps > 50);
  REQUIRE(summary.status == sim::RunStatus::kPartial);
  // Nobody listens any more: a command now says so and fails.
  REQUIRE(ctl(s.mission, {"abort", "--timeout-s", "1"}, dir / "abort2.log") == 1);
  REQUIRE_THAT(slurp(dir / "abort2.log"), Contains("no process of this mission listens"));
}

// Issue 31: when a process does not match, nothing said why. uavrelay-ctl status lists
// every process the mission file names; one not heard is "missing" with the likely
// cause from discovery, and the status is 3.
TEST_CASE("uavrelay-ctl status lists every process of the mission, and for one not heard the likely cause", "[services][fleet]") {
  const auto dir = fresh_dir("ctl-causes");
  const std::string m = mission_yaml(dir, domain::ctl_status_causes, 3000);
  fs::create_directories(dir / "alpha");
  const std::string alpha = mission_yaml(dir / "alpha", domain::ctl_status_causes, 3000, "  namespace: alpha\n");
  Swarm s{m, dir, {}, {}};
  s.start("recorder", {bin("uavrelay-recorder"), "--config", m});
  s.relay();
  s.tracker(1);
  s.tracker(2);
  // Tracker 3 joined another mission's namespace; no clock runs.
  s.start("tracker3-alpha", {bin("uavrelay-tracker"), "--id", "3", "--config", alpha});
  std::string status;
  int rc = -1;
  const bool heard = eventually([&] {
    rc = ctl(m, {"status", "--csv"}, dir / "status.csv");
    status = slurp(dir / "status.csv");
    for (const char* p : {"\nrecorder,", "\nrelay,", "\ntracker1,", "\ntracker2,"}) {
      if (status.find(p) == std::string::npos) return false;
    }
    return true;
  }, 90);
  INFO(status);
  REQUIRE(heard);
  REQUIRE(rc == 3);
  REQUIRE_THAT(status, Contains("\ntracker3,,,missing,,,,\"not in this mission's namespace: a tracker3 runs with namespace 'alpha'\""));
  REQUIRE_THAT(status, Contains("\nclock,,,missing,,,,\"not discovered: not running, or on another DDS domain\""));
}

TEST_CASE("fleet control by topic: a mission with start: command waits, ready, for START", "[services][fleet]") {
  const auto dir = fresh_dir("fleet-start");
  Swarm s{mission_yaml(dir, domain::fleet_start_command, 200, "  start: command\n"), dir, {}, {}};
  s.all_but_clock();
  Process& clock = s.clock();
  REQUIRE(eventually([&] { return clock.log().find("waiting for a START command") != std::string::npos; }, 60));
  REQUIRE(ctl(s.mission, {"status", "--csv"}, dir / "status.csv") == 0);
  const std::string status = slurp(dir / "status.csv");
  INFO(status);
  REQUIRE_THAT(status, Contains("\nclock,") && Contains(",ready,-1,"));
  REQUIRE(count_lines(dir / "out" / "traces" / "1_100_hybrid_F4.csv") <= 1);  // nothing flown yet
  REQUIRE(ctl(s.mission, {"start"}, dir / "start.log") == 0);
  REQUIRE(clock.wait(120) == 0);
  REQUIRE(s.by_name["recorder"]->wait(30) == 0);
  REQUIRE(slurp(dir / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(s.mission));
}

TEST_CASE("a killed recorder loses no row it reported, at most the rows in flight", "[services][faults]") {
  const auto dir = fresh_dir("recorder-kill");
  Swarm s{mission_yaml(dir, domain::killed_recorder, 3000), dir, {}, {}};
  s.all_but_clock();
  Process& clock = s.clock();
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  REQUIRE(eventually([&] { return count_lines(trace) > 300; }, 120));
  s.by_name["recorder"]->signal(SIGKILL);
  REQUIRE(s.by_name["recorder"]->wait(10) == 128 + SIGKILL);
  // The mission's infrastructure died: the clock aborts, and so does everyone.
  REQUIRE(clock.wait(60) == 4);
  for (const char* who : {"relay", "tracker1", "tracker2", "tracker3"}) REQUIRE(s.by_name[who]->wait(60) == 4);
  // The recorder reports a step done after writing its row, and the clock names the
  // first step the recorder did not report: every row before it is on disk.
  const std::string clock_log = clock.log();
  INFO(clock_log);
  const auto lost_at = clock_log.find("recorder silent for ");
  REQUIRE(lost_at != std::string::npos);
  long first_unreported = -1;
  REQUIRE(std::sscanf(clock_log.c_str() + lost_at, "recorder silent for %*f s at step %ld", &first_unreported) == 1);
  // The relay flew step R (its airframe record says so): tick R went out once everyone
  // had reported step R - W (the default lockstep window W = 3), so rows 0 .. R - W are
  // on disk: at most the W rows in flight can be missing.
  std::ifstream in(dir / "out" / "relay_airframe.state");
  std::stringstream text;
  text << in.rdbuf();
  const auto record = mission::parse_airframe(text.str());
  REQUIRE(record);
  const std::string written = slurp(trace);
  REQUIRE(!written.empty());
  REQUIRE(written.back() == '\n');  // no half row
  const auto rows = rows_of(trace);
  INFO("relay flew step " << record->step << ", rows on disk " << rows.size() << ", first step not reported "
                          << first_unreported);
  REQUIRE(static_cast<long>(rows.size()) >= first_unreported);
  REQUIRE(static_cast<std::int64_t>(rows.size()) >= record->step - 3 + 1);
  // And what is on disk is the in-process trace's beginning, byte for byte.
  const std::string expected = in_process_trace(s.mission);
  REQUIRE(expected.compare(0, written.size(), written) == 0);
}

// Issue 31: a mission launched again into the `out` of one interrupted mid-flight found
// that mission's airframe record there and resumed it (status 3, a trace unlike the
// in-process run's from the first row). The record names its run (the clock's run id,
// scenario, seed): another run's is not resumed, and the relay says so.
TEST_CASE("a process that meets a participant of its mission speaking another protocol version refuses to start, naming both",
          "[services][protocol]") {
  const auto dir = fresh_dir("protocol");
  const std::string m = mission_yaml(dir, domain::protocol_mismatch, 40);
  const std::string qos = std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml";
  const std::string ours = "protocol " + std::to_string(mission::kProtocolVersion) + " (uavrelay " +
                           std::string(uavrelay::build_info::version()) + ")";
  {
    // An older build (it announces no protocol) as tracker 7 of this mission's namespace.
    transport::Participant old_build({domain::protocol_mismatch, "uavrelay/tracker7", qos, "run=manual:old;mission=m.yaml", {}, {}});
    Process tracker({bin("uavrelay-tracker"), "--id", "1", "--config", m}, (dir / "tracker1.log").string());
    REQUIRE(tracker.wait(60) == 2);
    INFO(tracker.log());
    REQUIRE_THAT(tracker.log(), Contains("uavrelay/tracker1 speaks mission " + ours + ", but uavrelay/tracker7 on DDS domain " +
                                         std::to_string(domain::protocol_mismatch) + " speaks protocol 1 (none announced): "));
  }
  {
    // A newer one, announcing protocol 3: the clock refuses too.
    transport::Participant newer({domain::protocol_mismatch, "uavrelay/relay", qos, "run=manual:new;protocol=3;version=0.2.0", {}, {}});
    Process clock({bin("uavrelay-clock"), "--config", m}, (dir / "clock.log").string());
    REQUIRE(clock.wait(60) == 2);
    INFO(clock.log());
    REQUIRE_THAT(clock.log(), Contains("uavrelay/clock speaks mission " + ours + ", but uavrelay/relay on DDS domain " +
                                       std::to_string(domain::protocol_mismatch) + " speaks protocol 3 (uavrelay 0.2.0): "));
  }
  // The same processes with one protocol: the mission flies (the refusals above were the versions').
  Swarm s{m, dir / "flown", {}, {}};
  fs::create_directories(s.dir);
  s.all_but_clock();
  REQUIRE(s.clock().wait(120) == 0);
  // A process of this build announcing another version (the test-only flag) meets one
  // announcing this build's (this test's participant, which stays) and refuses.
  transport::Participant current({domain::protocol_mismatch, "uavrelay/recorder", qos,
                                  "run=manual:now;" + mission::protocol_announcement(uavrelay::build_info::version()), {}, {}});
  Process odd({bin("uavrelay-tracker"), "--id", "2", "--config", m, "--announce-protocol", "3"}, (dir / "odd.log").string());
  REQUIRE(odd.wait(60) == 2);
  INFO(odd.log());
  REQUIRE_THAT(odd.log(), Contains("uavrelay/tracker2 speaks mission protocol 3 (uavrelay "));
  // (whom it names first: this test's participant, or one of the mission just flown whose
  // departure discovery has not yet seen; each speaks this build's protocol)
  REQUIRE_THAT(odd.log(), Contains(" on DDS domain " + std::to_string(domain::protocol_mismatch) + " speaks protocol " +
                                   std::to_string(mission::kProtocolVersion) + " (uavrelay " +
                                   std::string(uavrelay::build_info::version()) + "): "));
}

TEST_CASE("waiting services do not spin, also while telemetry keeps arriving", "[services][faults]") {
  const auto dir = fresh_dir("no-spin");
  // A long lease: nobody gives up on the stopped clock during the measurement.
  std::string m = mission_yaml(dir, domain::waiting_no_spin, 400);
  {
    std::string text = slurp(m);
    text.replace(text.find("lease_s: 1.0"), 12, "lease_s: 30");
    std::ofstream(m) << text;
  }
  Swarm s{m, dir, {}, {}};
  Process& clock = s.paced();
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  REQUIRE(eventually([&] { return count_lines(trace) > 50; }, 120));
  // Freeze the clock between two steps: every other service now waits for a tick,
  // the relay with a tracker topic that keeps triggering (one rogue sample per ms).
  clock.signal(SIGSTOP);
  Flood trickle(domain::waiting_no_spin, 2, 1000.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::map<std::string, double> before;
  for (const char* who : {"relay", "recorder", "tracker1", "tracker2", "tracker3"}) before[who] = cpu_seconds(s.by_name[who]->pid());
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::map<std::string, double> used;
  for (auto& [who, b] : before) used[who] = cpu_seconds(s.by_name[who]->pid()) - b;
  trickle.stop();
  clock.signal(SIGCONT);
  for (auto& [who, u] : used) {
    INFO(who << " used " << u << " s of CPU in " << elapsed_s << " s of waiting");
    // A busy wait takes a whole core (or what a loaded machine leaves it, still far
    // more than this); waking per sample and per 20 ms poll costs a few percent.
    CHECK(u < 0.25 * elapsed_s);
  }
  REQUIRE(trickle.written() > 0);
  REQUIRE(clock.wait(240) == 0);
  REQUIRE(s.by_name["recorder"]->wait(30) == 0);
  REQUIRE_THAT(slurp(dir / "out" / "relay_samples.csv"), Contains("0,rejected_unknown_id,"));
}

TEST_CASE("under a flood of 100 000 samples/s on a tracker's topic the relay plans every step and counts what it rejects",
          "[services][faults]") {
  const auto dir = fresh_dir("flood");
  // Paced at 100 steps/s: the flood runs for at least the 2 s of the mission.
  Swarm s{mission_yaml(dir, domain::flood, 200), dir, {}, {}};
  Process& clock = s.paced();
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  REQUIRE(eventually([&] { return count_lines(trace) > 5; }, 120));
  const long before_kb = rss_kb(s.by_name["relay"]->pid());
  PeakRss relay_rss(s.by_name["relay"]->pid());
  Flood flood(domain::flood, 2, 100000.0);
  const int rc = clock.wait(600);
  flood.stop();
  relay_rss.stop();
  // The clock never went on without anyone, and the relay skipped no step.
  REQUIRE(rc == 0);
  const int relay_rc = s.by_name["relay"]->wait(30);
  const std::string log = s.by_name["relay"]->log();
  INFO(log);
  WARN("flood: " << flood.written() << " samples in " << flood.seconds() << " s ("
                 << static_cast<long>(static_cast<double>(flood.written()) / std::max(flood.seconds(), 1e-9))
                 << " per second; the machine sets what it can send)");
  // Every step is a row. In lockstep a genuine sample crowded out of the keyless topic's
  // history by the flood is a sample the in-process run fused: its step is incomplete
  // (relay_telemetry2, the README's rule), exactly the steps tracker 2 was not heard; a
  // row is also marked where the relay's output came too late for the recorder (the
  // flood competes for the two cores). Relay and recorder say so with status 3.
  const int recorder_rc = s.by_name["recorder"]->wait(30);
  const auto rows = rows_of(trace);
  REQUIRE(rows.size() == 200);
  const auto header = rows_header(trace);
  long marked = 0, unheard = 0;
  for (const auto& r : rows) {
    const bool heard = r[col(header, "tracker2_heard")] == "1";
    const std::string missing = r[col(header, "missing")];
    INFO("step " << r[0] << ": heard " << heard << ", missing " << missing);
    if (!heard) ++unheard;
    REQUIRE((missing.find("relay_telemetry2") != std::string::npos) == !heard);
    if (r[col(header, "complete")] == "1") continue;
    ++marked;
    REQUIRE_THAT(missing, Contains("relay_"));
  }
  REQUIRE(relay_rc == (unheard > 0 ? 3 : 0));
  REQUIRE_THAT(log, Contains(std::string(mission::describe_exit(relay_rc)) + " at step 199"));
  REQUIRE(recorder_rc == (marked > 0 ? 3 : 0));
  if (marked > 0) WARN(marked << " rows marked incomplete under the flood (" << unheard << " of them for tracker 2's crowded-out telemetry)");
  // Every flood sample the relay took was counted, and the log names sender and field.
  const std::string counts = slurp(dir / "out" / "relay_samples.csv");
  INFO(counts);
  const auto at = counts.find("0,rejected_unknown_id,");
  REQUIRE(at != std::string::npos);
  const long rejected = std::stol(counts.substr(at + std::string("0,rejected_unknown_id,").size()));
  REQUIRE(rejected > 0);
  REQUIRE(rejected <= flood.written());
  REQUIRE_THAT(log, Contains("rejected sample #1 on rt/tracker2/telemetry (uav_id 9"));
  // Memory stays bounded: rejected samples are counted, not kept (the gate's own
  // invariant is fuzzed, tests/fuzz/fuzz_telemetry); what the relay holds is the
  // reader's bounded history. Under ASan freed memory sits in a 256 MB quarantine, so
  // resident memory says nothing there: only the release pass checks the bound.
  // The bound: 4 MB of slack for the process's own churn plus 16 bytes per rejected
  // sample (a kept sample is about 100 bytes: keeping them fails this).
  [[maybe_unused]] const long growth_kb = relay_rss.peak_kb() - before_kb;
  const long bound_kb = 4 * 1024 + 16 * rejected / 1024;
  WARN("relay resident memory: " << before_kb << " kB before the flood, peak " << relay_rss.peak_kb()
                                 << " kB while it rejected " << rejected << " samples (bound: +" << bound_kb << " kB)");
#if defined(__SANITIZE_ADDRESS__)
  WARN("memory bound not checked under AddressSanitizer (its quarantine keeps freed memory resident)");
#else
  REQUIRE(before_kb > 0);
  REQUIRE(growth_kb < bound_kb);
#endif
}

namespace {
// Stands in for a PX4 autopilot's uXRCE-DDS bridge: vehicle_local_position at 50 Hz on
// rt/<ns>/fmu/out/vehicle_local_position, best effort, for a vehicle whose EKF2 started
// at `ref` and which flies the mission-frame path `enu(t)` (t: wall seconds since start).
// Its clock booted 1000 s before the test; every 25th sample claims no valid position.
// The mission runs `time_scale` times faster than wall time, so the velocity it reports
// is per mission second (at x1, as in flight, the two agree) and the relay's innovation
// gate sees a consistent track.
class FakePx4 {
 public:
  FakePx4(int domain, const std::string& ns, autopilot::Geodetic origin, autopilot::Geodetic ref, double time_scale)
      : time_scale_(time_scale),
        participant_({domain, "px4", std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml", "", {}, {}}),
        writer_(participant_.writer<px4_msgs::msg::VehicleLocalPositionPubSubType>(
            transport::px4_topic(ns, "out", "vehicle_local_position"), transport::kPx4Qos)),
        frame_(origin, ref),
        ref_(ref),
        thread_([this] { run(); }) {}
  ~FakePx4() {
    stop_ = true;
    thread_.join();
  }
  static Eigen::Vector3d enu(double t) { return {1000.0 + 20.0 * t, 2000.0, 100.0}; }
  [[nodiscard]] long invalid_sent() const { return invalid_.load(); }

 private:
  void run() {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; !stop_; ++i) {
      const double t = 0.02 * static_cast<double>(i);
      std::this_thread::sleep_until(t0 + std::chrono::duration<double>(t));
      const Eigen::Vector3d p = frame_.ned_from_enu_m(enu(t));
      const Eigen::Vector3d v = frame_.ned_from_enu_rate(enu(t), {20.0 / time_scale_, 0.0, 0.0});
      px4_msgs::msg::VehicleLocalPosition m;
      m.timestamp(static_cast<std::uint64_t>((1000.0 + t) * 1e6));
      m.timestamp_sample(m.timestamp());
      const bool valid = i % 25 != 24;
      m.xy_valid(valid), m.z_valid(true), m.v_xy_valid(true), m.v_z_valid(true);
      m.x(static_cast<float>(p.x())), m.y(static_cast<float>(p.y())), m.z(static_cast<float>(p.z()));
      m.vx(static_cast<float>(v.x())), m.vy(static_cast<float>(v.y())), m.vz(static_cast<float>(v.z()));
      m.heading(static_cast<float>(autopilot::ned_yaw_from_enu(0.0)));
      m.xy_global(true), m.z_global(true);
      m.ref_lat(ref_.lat_deg), m.ref_lon(ref_.lon_deg), m.ref_alt(static_cast<float>(ref_.alt_m));
      if (writer_.write(m) && !valid) ++invalid_;
    }
  }
  double time_scale_;
  transport::Participant participant_;
  transport::Writer<px4_msgs::msg::VehicleLocalPositionPubSubType> writer_;
  autopilot::FrameMap frame_;
  autopilot::Geodetic ref_;
  std::atomic<bool> stop_{false};
  std::atomic<long> invalid_{0};
  std::thread thread_;
};

// A stand-in for the relay airframe's PX4: it publishes its vehicle_local_position at
// 50 Hz (wall), starting at `start_enu` and stamped on its own boot clock (1000 s at
// start), and "flies" each trajectory_setpoint perfectly: the next sample is at the
// setpoint's position, at rest, facing its yaw. It keeps every setpoint and mode
// message with its boot time of arrival, and every position it published (mission ENU,
// from the float32 values sent).
class FakeRelayPx4 {
 public:
  struct Received {
    px4_msgs::msg::TrajectorySetpoint setpoint;
    double boot_s;  ///< the fake's boot clock when it arrived
  };
  FakeRelayPx4(int domain, const std::string& ns, autopilot::Geodetic origin, autopilot::Geodetic ref, Eigen::Vector3d start_enu)
      : participant_({domain, "px4relay", std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml", "", {}, {}}),
        writer_(participant_.writer<px4_msgs::msg::VehicleLocalPositionPubSubType>(
            transport::px4_topic(ns, "out", "vehicle_local_position"), transport::kPx4Qos)),
        setpoints_(participant_.reader<px4_msgs::msg::TrajectorySetpointPubSubType>(transport::px4_topic(ns, "in", "trajectory_setpoint"),
                                                                                   transport::kPx4Qos)),
        modes_(participant_.reader<px4_msgs::msg::OffboardControlModePubSubType>(transport::px4_topic(ns, "in", "offboard_control_mode"),
                                                                                transport::kPx4Qos)),
        frame_(origin, ref),
        ref_(ref),
        ned_(frame_.ned_from_enu_m(start_enu).cast<float>()),
        thread_([this] { run(); }) {}
  ~FakeRelayPx4() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  // After stop():
  [[nodiscard]] const std::vector<Received>& setpoints() const { return received_; }
  [[nodiscard]] const std::vector<px4_msgs::msg::OffboardControlMode>& modes() const { return mode_msgs_; }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& published_enu() const { return published_; }
  [[nodiscard]] Eigen::Vector3d enu_of(const std::array<float, 3>& ned) const {
    return frame_.enu_from_ned_m(Eigen::Vector3d(ned[0], ned[1], ned[2]));
  }

 private:
  void run() {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<px4_msgs::msg::TrajectorySetpoint> got;
    std::vector<px4_msgs::msg::OffboardControlMode> got_modes;
    for (long i = 0; !stop_; ++i) {
      std::this_thread::sleep_until(t0 + std::chrono::milliseconds(20 * i));
      const double boot_s = 1000.0 + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      got.clear();
      got_modes.clear();
      setpoints_.take(got);
      modes_.take(got_modes);
      for (const auto& g : got) received_.push_back({g, boot_s});
      mode_msgs_.insert(mode_msgs_.end(), got_modes.begin(), got_modes.end());
      if (!got.empty()) {  // fly it: be there, at rest, facing its yaw
        ned_ = Eigen::Vector3f(got.back().position()[0], got.back().position()[1], got.back().position()[2]);
        yaw_ = got.back().yaw();
      }
      px4_msgs::msg::VehicleLocalPosition m;
      m.timestamp(static_cast<std::uint64_t>(boot_s * 1e6));
      m.timestamp_sample(m.timestamp());
      m.xy_valid(true), m.z_valid(true), m.v_xy_valid(true), m.v_z_valid(true);
      m.x(ned_.x()), m.y(ned_.y()), m.z(ned_.z());
      m.vx(0.0F), m.vy(0.0F), m.vz(0.0F);
      m.heading(yaw_);
      m.xy_global(true), m.z_global(true);
      m.ref_lat(ref_.lat_deg), m.ref_lon(ref_.lon_deg), m.ref_alt(static_cast<float>(ref_.alt_m));
      if (writer_.write(m)) published_.push_back(frame_.enu_from_ned_m(ned_.cast<double>()));
    }
  }
  transport::Participant participant_;
  transport::Writer<px4_msgs::msg::VehicleLocalPositionPubSubType> writer_;
  transport::Reader<px4_msgs::msg::TrajectorySetpointPubSubType> setpoints_;
  transport::Reader<px4_msgs::msg::OffboardControlModePubSubType> modes_;
  autopilot::FrameMap frame_;
  autopilot::Geodetic ref_;
  Eigen::Vector3f ned_;
  float yaw_ = 0.0F;
  std::vector<Received> received_;
  std::vector<px4_msgs::msg::OffboardControlMode> mode_msgs_;
  std::vector<Eigen::Vector3d> published_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};
}  // namespace

TEST_CASE("autopilot: the relay flies from its PX4's position, streams its plan as setpoints, and meets its planning deadline",
          "[services][px4]") {
  const auto dir = fresh_dir("px4relay");
  const autopilot::Geodetic origin{47.3977, 8.5456, 488.0};
  const std::string extra = "  time: realtime\n  time_scale: 10\n  origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488}\n";
  {
    // Without mission.origin, or in lockstep, the relay refuses to start (status 2).
    Process no_origin({bin("uavrelay-relay"), "--source", "px4", "--config", mission_yaml(dir, domain::px4_relay, 60)}, (dir / "no-origin.log").string());
    REQUIRE(no_origin.wait(60) == 2);
    REQUIRE_THAT(no_origin.log(), Contains("--source px4 needs mission.origin"));
    Process lockstep({bin("uavrelay-relay"), "--source", "px4", "--config",
                      mission_yaml(dir, domain::px4_relay, 60, "  origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488}\n")},
                     (dir / "lockstep.log").string());
    REQUIRE(lockstep.wait(60) == 2);
    REQUIRE_THAT(lockstep.log(), Contains("--source px4 flies in real time"));
  }
  // 60 steps of 2 s at x10, horizon 6 and a deadline no search meets: every plan that
  // needs more than the first check's nodes is cut. The relay airframe is PX4 vehicle
  // px4_9, its EKF origin 2 km from the mission's, starting 5 km east and 3 km south of
  // the trackers' area (the simulated relay would start at their centroid).
  const Eigen::Vector3d start_enu(5000.0, -3000.0, 100.0);
  Swarm s{mission_yaml(dir, domain::px4_relay, 60, extra, "hybrid", 6), dir, {}, {}};
  FakeRelayPx4 px4(domain::px4_relay, "px4_9", origin, {47.4100, 8.5300, 470.0}, start_enu);
  s.start("recorder", {bin("uavrelay-recorder"), "--config", s.mission});
  s.start("relay", {bin("uavrelay-relay"), "--config", s.mission, "--source", "px4", "--px4-namespace", "px4_9",
                    "--plan-budget-ms", "0.000001"});
  for (int id = 1; id <= 3; ++id) s.tracker(id);
  Process& clock = s.clock();
  REQUIRE(clock.wait(240) == 0);
  const int rc = s.by_name["recorder"]->wait(60);
  const int relay_rc = s.by_name["relay"]->wait(60);
  px4.stop();
  const std::string rlog = s.by_name["relay"]->log();
  INFO(rlog);
  REQUIRE(relay_rc == 0);
  REQUIRE(rc == recorder_status_for(dir / "out" / "traces" / "1_100_hybrid_F6.csv", s.by_name["recorder"]->log()));  // real time on a loaded machine: a late row is marked
  REQUIRE_THAT(rlog, Contains("own state from PX4: rt/px4_9/fmu/out/vehicle_local_position"));
  REQUIRE_THAT(rlog, Contains("planning deadline (1e-06 ms) reached after"));
  REQUIRE_THAT(rlog, Contains("steps flew the best plan found by the planning deadline"));

  // The trace's relay is the airframe: each row's position is one the autopilot
  // reported (through both frames and back), starting where the airframe was. (No
  // check of step lengths: the stand-in jumps to each setpoint when it arrives, so a
  // step may see the airframe before or after the previous plan's move.)
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F6.csv";
  const auto rows = rows_of(trace);
  const auto header = rows_header(trace);
  REQUIRE(rows.size() == 60);
  const std::size_t rx = col(header, "relay_x_m"), ry = col(header, "relay_y_m");
  const auto& published = px4.published_enu();
  REQUIRE(!published.empty());
  int reported = 0;
  std::optional<Eigen::Vector2d> previous;
  for (const auto& r : rows) {
    const Eigen::Vector2d at(std::stod(r[rx]), std::stod(r[ry]));
    const bool from_px4 = std::any_of(published.begin(), published.end(),
                                      [&](const Eigen::Vector3d& p) { return (p.head<2>() - at).norm() < 0.01; });
    reported += from_px4 ? 1 : 0;
    previous = at;
  }
  CHECK((Eigen::Vector2d(std::stod(rows.front()[rx]), std::stod(rows.front()[ry])) - start_enu.head<2>()).norm() < 0.01);
  REQUIRE(reported >= 54);  // 90 %: a step the fake's thread missed by 0.5 s flies the relay's own prediction
  REQUIRE((*previous - start_enu.head<2>()).norm() > 500.0);  // and the airframe went somewhere

  // The stream: position and velocity control, every setpoint a complete target in the
  // vehicle's own NED frame, stamped on the autopilot's clock, at least 2 Hz.
  const auto& sps = px4.setpoints();
  REQUIRE(sps.size() >= 60);
  REQUIRE(px4.modes().size() >= sps.size() - 2);
  for (const auto& mo : px4.modes()) {
    REQUIRE((mo.position() && mo.velocity()));
    REQUIRE_FALSE((mo.acceleration() || mo.attitude() || mo.body_rate() || mo.thrust_and_torque() || mo.direct_actuator()));
  }
  std::vector<double> gaps;
  for (std::size_t i = 0; i < sps.size(); ++i) {
    const auto& sp = sps[i].setpoint;
    for (int k = 0; k < 3; ++k) {
      REQUIRE(std::isfinite(sp.position()[static_cast<std::size_t>(k)]));
      REQUIRE(std::isfinite(sp.velocity()[static_cast<std::size_t>(k)]));
      REQUIRE(std::isnan(sp.acceleration()[static_cast<std::size_t>(k)]));
    }
    REQUIRE(px4.enu_of(sp.position()).z() == Approx(0.0).margin(0.05));  // the scenario's altitude_m (published.yaml: 0)
    const double stamp_s = static_cast<double>(sp.timestamp()) * 1e-6;
    REQUIRE(stamp_s <= sps[i].boot_s + 0.01);  // not from the future
    REQUIRE(stamp_s >= sps[i].boot_s - 30.0);  // the autopilot's boot clock, not the companion's epoch
    if (i > 0) gaps.push_back(stamp_s - static_cast<double>(sps[i - 1].setpoint.timestamp()) * 1e-6);
  }
  std::sort(gaps.begin(), gaps.end());
  REQUIRE(gaps[gaps.size() / 2] <= 0.5);  // 10 Hz by default; 2 Hz is PX4's floor (a 5x margin for a loaded machine)
  // The targets are the relay's moves: most positions it reported after the start are
  // targets it sent before.
  int targeted = 0;
  for (const auto& r : rows) {
    const Eigen::Vector2d at(std::stod(r[rx]), std::stod(r[ry]));
    targeted += std::any_of(sps.begin(), sps.end(), [&](const FakeRelayPx4::Received& x) {
      return (px4.enu_of(x.setpoint.position()).head<2>() - at).norm() < 0.01;
    });
  }
  REQUIRE(targeted >= 50);
  REQUIRE_THAT(rlog, Contains("setpoints sent to rt/px4_9/fmu/in/trajectory_setpoint"));
}

TEST_CASE("autopilot: a tracker fed by PX4's vehicle_local_position flies in the mission frame", "[services][px4]") {
  const auto dir = fresh_dir("px4");
  const autopilot::Geodetic origin{47.3977, 8.5456, 488.0};
  // 60 steps of 2 s at x10: 12 s. Tracker 1 is the PX4 vehicle px4_1, whose EKF origin
  // is 1.3 km north-west of the mission's (1.1 km north, 0.75 km west) and 12 m higher.
  const std::string extra = "  time: realtime\n  time_scale: 10\n  origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488}\n";
  Swarm s{mission_yaml(dir, domain::px4_tracker, 60, extra), dir, {}, {}};
  {
    // Without mission.origin, or in lockstep, the adapter refuses to start (status 2).
    Process no_origin({bin("uavrelay-tracker"), "--id", "1", "--source", "px4", "--config", mission_yaml(dir, domain::px4_tracker, 60)},
                      (dir / "no-origin.log").string());
    REQUIRE(no_origin.wait(60) == 2);
    REQUIRE_THAT(no_origin.log(), Contains("--source px4 needs mission.origin"));
    Process lockstep({bin("uavrelay-tracker"), "--id", "1", "--source", "px4", "--config",
                      mission_yaml(dir, domain::px4_tracker, 60, "  origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488}\n")},
                     (dir / "lockstep.log").string());
    REQUIRE(lockstep.wait(60) == 2);
    REQUIRE_THAT(lockstep.log(), Contains("--source px4 flies in real time"));
  }
  s.mission = mission_yaml(dir, domain::px4_tracker, 60, extra);
  FakePx4 px4(domain::px4_tracker, "px4_1", origin, {47.4077, 8.5356, 500.0}, 10.0);
  Process& clock = s.with_px4_tracker1();
  REQUIRE(clock.wait(240) == 0);
  const int rc = s.by_name["recorder"]->wait(60);
  INFO(s.by_name["tracker1"]->log());
  REQUIRE(s.by_name["tracker1"]->wait(60) == 0);
  REQUIRE(rc == recorder_status_for(dir / "out" / "traces" / "1_100_hybrid_F4.csv", s.by_name["recorder"]->log()));  // real time on a loaded machine: a late row is marked
  const std::string tlog = s.by_name["tracker1"]->log();
  REQUIRE_THAT(tlog, Contains("telemetry from PX4: rt/px4_1/fmu/out/vehicle_local_position"));
  // The invalid samples are counted and named by their PX4 field.
  REQUIRE_THAT(tlog, Contains("rejected: xy_valid is false"));
  REQUIRE(px4.invalid_sent() > 0);
  // The trace: tracker 1 is where the fake autopilot flew it, in the mission frame
  // (x grows at 20 m/s of wall time from 1000 m, y 2000 m), not the scenario's path;
  // the relay heard it and its estimate follows.
  const fs::path trace = dir / "out" / "traces" / "1_100_hybrid_F4.csv";
  const auto rows = rows_of(trace);
  const auto header = rows_header(trace);
  REQUIRE(rows.size() == 60);
  const std::size_t x = col(header, "tracker1_x_m"), y = col(header, "tracker1_y_m"), ex = col(header, "est1_x_m"),
                    ey = col(header, "est1_y_m"), heard = col(header, "tracker1_heard"), missing = col(header, "missing");
  double last_x = 0.0;
  int heard_rows = 0, placed = 0;
  for (const auto& r : rows) {
    if (r[x].empty() || r[x] == "nan") continue;
    // A step without a fresh fix (a loaded machine can delay the first ones): the row is
    // marked "truth1" missing and holds the scenario's truth, not the autopilot's.
    if (r[missing].find("truth1") != std::string::npos) continue;
    ++placed;
    const double px = std::stod(r[x]), py = std::stod(r[y]);
    REQUIRE(py == Approx(2000.0).margin(0.05));
    REQUIRE(px >= 1000.0 - 0.05);
    REQUIRE(px >= last_x - 0.05);
    last_x = px;
    if (r[heard] == "1") {
      ++heard_rows;
      REQUIRE(std::hypot(std::stod(r[ex]) - px, std::stod(r[ey]) - py) < 50.0);
    }
  }
  REQUIRE(placed >= 55);
  REQUIRE(last_x > 1000.0 + 20.0 * 5.0);  // it moved for most of the 12 s
  REQUIRE(heard_rows >= 45);
}

namespace {
// vehicle_local_position as a later PX4 release might send it: this message set's
// fields and a double more at the end (same topic, same type name: Fast DDS matches it).
class NewerLocalPositionType : public px4_msgs::msg::VehicleLocalPositionPubSubType {
 public:
  NewerLocalPositionType() { m_typeSize += 8; }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!VehicleLocalPositionPubSubType::serialize(data, payload) || payload->length + 8 > payload->max_size) return false;
    std::memset(payload->data + payload->length, 0, 8);
    payload->length += 8;
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    auto base = VehicleLocalPositionPubSubType::getSerializedSizeProvider(data);
    return [base] { return base() + 8; };
  }
};
}  // namespace

TEST_CASE("autopilot: a PX4 of another release is named, its samples refused, never read at the wrong offsets",
          "[services][px4]") {
  const auto dir = fresh_dir("px4other");
  const std::string extra = "  time: realtime\n  time_scale: 10\n  origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488}\n";
  Swarm s{mission_yaml(dir, domain::px4_other_version, 60, extra), dir, {}, {}};
  // Tracker 1's autopilot sends a valid fix at 50 Hz (wall) in a later release's layout.
  transport::Participant px4({domain::px4_other_version, "px4", std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml", "", {}, {}});
  auto writer = px4.writer<NewerLocalPositionType>(transport::px4_topic("px4_1", "out", "vehicle_local_position"), transport::kPx4Qos);
  px4_msgs::msg::VehicleLocalPosition m;
  m.xy_valid(true), m.z_valid(true), m.v_xy_valid(true), m.v_z_valid(true), m.xy_global(true), m.z_global(true);
  m.ref_lat(47.3977), m.ref_lon(8.5456), m.ref_alt(488.0f);
  std::atomic<bool> stop{false};
  std::thread autopilot([&] {
    for (std::uint64_t i = 0; !stop; ++i) {
      m.timestamp((1000 + i) * 20000u);
      m.timestamp_sample(m.timestamp());
      (void)writer.write(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  Process& clock = s.with_px4_tracker1();
  const int clock_rc = clock.wait(240);
  const int tracker_rc = s.by_name["tracker1"]->wait(60);
  const int recorder_rc = s.by_name["recorder"]->wait(60);
  stop = true;
  autopilot.join();
  const std::string log = s.by_name["tracker1"]->log();
  INFO(log);
  REQUIRE(clock_rc == 0);
  REQUIRE(tracker_rc == 0);
  // No step had tracker 1's autopilot: every row is marked, the recording incomplete.
  REQUIRE(recorder_rc == 3);
  const px4_msgs::msg::VehicleLocalPositionPubSubType ours;
  const std::uint32_t our_bytes = const_cast<px4_msgs::msg::VehicleLocalPositionPubSubType&>(ours).getSerializedSizeProvider(&m)();
  const std::string named = fmt::format("PX4 sends rt/px4_1/fmu/out/vehicle_local_position samples of {} bytes where px4_msgs "
                                        "v1.15.4's are {}: the autopilot flies another PX4 version's messages",
                                        our_bytes + 8, our_bytes);
  // Named once, counted in the summary, never taken for a fix.
  REQUIRE_THAT(log, Contains(named));
  REQUIRE(log.find(named) == log.rfind(named));
  REQUIRE_THAT(log, Contains(" x another PX4 message set"));
  REQUIRE_THAT(log, Contains("60 steps without a fresh fix"));
  const auto rows = rows_of(dir / "out" / "traces" / "1_100_hybrid_F4.csv");
  const auto header = rows_header(dir / "out" / "traces" / "1_100_hybrid_F4.csv");
  REQUIRE(rows.size() == 60);
  for (const auto& r : rows) REQUIRE_THAT(r[col(header, "missing")], Contains("truth1"));
}

namespace {
// A fleet's certificates, governance and permissions (configs/security/make-certs) in
// dir/`name`; `args` go to the script.
fs::path make_fleet(const fs::path& dir, const std::string& name = "security", const std::string& args = "") {
  const auto out = dir / name;
  const std::string cmd = std::string(UAVRELAY_SOURCE_DIR) + "/configs/security/make-certs --out " + out.string() + " " +
                          args + " >> " + (dir / "make-certs.log").string() + " 2>&1";
  INFO(cmd);
  REQUIRE(std::system(cmd.c_str()) == 0);
  return out;
}
transport::SecuritySettings security_of(const fs::path& fleet, const std::string& identity) {
  return services::security_settings(fleet.string(), identity);
}
void run_shell(const std::string& cmd) {
  INFO(cmd);
  REQUIRE(std::system(cmd.c_str()) == 0);
}
std::string qos_file() { return std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml"; }
using TelemetryPubSub = uavrelay_msgs::msg::TrackerTelemetryPubSubType;

// Writes a sample every 5 ms on `writer` until stopped: `uav_id`, a position 5000 km
// off every tracker (fused, it would drag the estimate away; the gate would count it).
class Injector {
 public:
  Injector(transport::Writer<TelemetryPubSub>& w, std::uint32_t uav_id) : thread_([this, &w, uav_id] {
    uavrelay_msgs::msg::TrackerTelemetry m;
    m.uav_id(uav_id);
    m.position_m({5.0e6, 5.0e6, 0.0});
    for (std::int64_t i = 0; !stop_; ++i) {
      m.step(i % 50);
      m.t_s(2.0 * static_cast<double>(i % 50));
      (void)w.write(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }) {}
  ~Injector() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};
}  // namespace

// The reader end of the start-probe test, run as a process of its own (a hidden tag:
// only ever started by that test): reads tracker 1's telemetry on the domain in
// UAVRELAY_PROBE_DOMAIN until a sample arrives, then says what take() returned.
TEST_CASE("start probe reader (started by the start-probe test)", "[.probe-reader]") {
  const char* domain = std::getenv("UAVRELAY_PROBE_DOMAIN");
  REQUIRE(domain != nullptr);
  transport::Participant p({std::atoi(domain), "probe-reader", qos_file(), "", {}, {}});
  auto reader = p.reader<TelemetryPubSub>(transport::Topics().telemetry(1), transport::kTelemetryQos);
  std::vector<uavrelay_msgs::msg::TrackerTelemetry> got;
  REQUIRE(eventually([&] { return reader.take(got) > 0; }, 120));
  std::cout << "probes dropped: " << reader.probes() << ", samples: " << got.size() << ", first step: " << got[0].step()
            << std::endl;
}

TEST_CASE("start probes: a matched reader that cannot acknowledge keeps the probe unacknowledged, and readers drop probes",
          "[services][transport]") {
  // A stopped process stands for a reader that can never acknowledge (Fast DDS 2.9.1's
  // secure start that matched a reader without the writer's keys: docs/security.md).
  const auto dir = fresh_dir("probe");
  transport::Participant p({domain::start_probe, "probe-writer", qos_file(), "", {}, {}});
  auto writer = p.writer<TelemetryPubSub>(transport::Topics().telemetry(1), transport::kTelemetryQos);
  REQUIRE(writer.acked());  // nothing written: nothing to acknowledge
  ::setenv("UAVRELAY_PROBE_DOMAIN", std::to_string(domain::start_probe).c_str(), 1);
  Process reader({fs::read_symlink("/proc/self/exe").string(), "[.probe-reader]"}, (dir / "reader.log").string());
  ::unsetenv("UAVRELAY_PROBE_DOMAIN");
  // The one reader is the child (its own domain, tests/dds-domains.txt: this test once
  // shared 186 with the live-view test, whose readers of rt/tracker1/telemetry would
  // make the count 3). A child that died is said at once, with its log, not after 120 s.
  REQUIRE(eventually([&] { return writer.matched() >= 1 || !reader.running(); }, 120));
  INFO("reader: " << reader.log());
  REQUIRE(reader.running());
  REQUIRE(writer.matched() == 1);
  reader.signal(SIGSTOP);
  REQUIRE(writer.probe());
  // Stopped, the reader cannot acknowledge: the probe stays pending however long.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  REQUIRE(writer.matched() == 1);
  REQUIRE_FALSE(writer.acked());
  reader.signal(SIGCONT);
  REQUIRE(eventually([&] { return writer.acked(); }, 120));
  // The probe reached the reader, which dropped and counted it; the real sample after
  // it is the first take() returns.
  uavrelay_msgs::msg::TrackerTelemetry m;
  m.uav_id(1);
  m.step(5);
  REQUIRE(writer.write(m));
  REQUIRE(reader.wait(120) == 0);
  REQUIRE_THAT(reader.log(), Contains("probes dropped: 1, samples: 1, first step: 5"));
}

// Participants outside the mission (no identity): one with a reader on every topic of
// the paper mission and, when `inject`, another with a writer on every topic a mission
// process reads, writing what would end or derail the mission if it were delivered: a
// last tick at step 3, an ABORT, the recorder's reports of far steps, telemetry, truth
// and a relay state millions of metres away. The readers do not count the writers'
// own samples (told apart by those values), and each injecting writer matches the
// reader of its topic: matched() counts everything else.
namespace um = uavrelay_msgs::msg;
class Outsider {
 public:
  Outsider(int domain, bool inject)
      : p_({domain, "outsider", qos_file(), "", {}, {}}),
        w_({domain, "outsider-writer", qos_file(), "", {}, {}}),
        clock_(p_.reader<um::ClockTickPubSubType>(t_.clock(), transport::kClockQos)),
        done_(p_.reader<um::StepDonePubSubType>(t_.step_done(), transport::kStepDoneQos)),
        command_(p_.reader<um::MissionCommandPubSubType>(t_.command(), transport::kCommandQos)),
        health_(p_.reader<um::ProcessHealthPubSubType>(t_.health(), transport::kHealthQos)),
        state_(p_.reader<um::RelayStatePubSubType>(t_.relay_state(), transport::kRelayStateQos)),
        estimates_(p_.reader<um::TrackerEstimatePubSubType>(t_.relay_estimates(), transport::kRelayOutputQos)),
        plan_(p_.reader<um::RelayPlanPubSubType>(t_.relay_plan(), transport::kRelayOutputQos)) {
    for (std::uint32_t id = 1; id <= 3; ++id) {
      telemetry_.push_back(p_.reader<TelemetryPubSub>(t_.telemetry(id), transport::kTelemetryQos));
      truth_.push_back(p_.reader<um::SimTruthPubSubType>(t_.truth(id), transport::kTelemetryQos));
    }
    if (!inject) return;
    w_clock_.emplace(w_.writer<um::ClockTickPubSubType>(t_.clock(), transport::kClockQos));
    w_command_.emplace(w_.writer<um::MissionCommandPubSubType>(t_.command(), transport::kCommandQos));
    w_done_.emplace(w_.writer<um::StepDonePubSubType>(t_.step_done(), transport::kStepDoneQos));
    w_telemetry_.emplace(w_.writer<TelemetryPubSub>(t_.telemetry(2), transport::kTelemetryQos));
    w_truth_.emplace(w_.writer<um::SimTruthPubSubType>(t_.truth(1), transport::kTelemetryQos));
    w_state_.emplace(w_.writer<um::RelayStatePubSubType>(t_.relay_state(), transport::kRelayStateQos));
    thread_ = std::thread([this] {
      for (std::int64_t i = 0; !stop_; ++i) {
        um::ClockTick tick;
        tick.step(3);
        tick.last(true);
        (void)w_clock_->write(tick);
        um::MissionCommand c;
        c.command(um::MissionCommand_Constants::ABORT);
        c.issuer("outsider");
        (void)w_command_->write(c);
        um::StepDone d;
        d.participant("recorder");
        d.step(kFar + i);
        (void)w_done_->write(d);
        um::TrackerTelemetry t;
        t.uav_id(2);
        t.step(i % 50);
        t.position_m({5.0e6, 5.0e6, 0.0});
        (void)w_telemetry_->write(t);
        um::SimTruth truth;
        truth.uav_id(1);
        truth.step(i % 50);
        truth.position_m({-5.0e6, 0.0, 0.0});
        (void)w_truth_->write(truth);
        um::RelayState st;
        st.step(i % 50);
        st.position_m({9.0e6, 9.0e6});
        (void)w_state_->write(st);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  ~Outsider() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// Takes what arrived (call it while the mission runs: the readers keep a bounded history).
  void poll() {
    for (const auto& [topic, k] : take()) totals_[topic] += k;
  }
  /// Samples read per topic so far, not counting the injecting writer's.
  std::map<std::string, std::size_t> read() {
    poll();
    return totals_;
  }
  /// Runs `launch` to its end, reading meanwhile; its status.
  int fly(Process& launch) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(240);  // as launch.wait(240)
    while (launch.running() && std::chrono::steady_clock::now() < until) {
      poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return launch.wait(30);
  }

 private:
  std::map<std::string, std::size_t> take() {
    std::map<std::string, std::size_t> n;
    n["clock"] = count(clock_, [](const um::ClockTick& t) { return t.step() == 3 && t.last(); });
    n["step_done"] = count(done_, [](const um::StepDone& d) { return d.step() >= kFar; });
    n["command"] = count(command_, [](const um::MissionCommand& c) { return c.issuer() == "outsider"; });
    n["health"] = count(health_, [](const um::ProcessHealth&) { return false; });
    n["relay/state"] = count(state_, [](const um::RelayState& x) { return x.position_m()[0] == 9.0e6; });
    n["relay/estimates"] = count(estimates_, [](const um::TrackerEstimate&) { return false; });
    n["relay/plan"] = count(plan_, [](const um::RelayPlan&) { return false; });
    for (std::size_t i = 0; i < 3; ++i) {
      n["tracker" + std::to_string(i + 1) + "/telemetry"] =
          count(telemetry_[i], [](const um::TrackerTelemetry& x) { return x.position_m()[0] == 5.0e6; });
      n["tracker" + std::to_string(i + 1) + "/truth"] = count(truth_[i], [](const um::SimTruth& x) { return x.position_m()[0] == -5.0e6; });
    }
    return n;
  }

 public:
  /// Matches beyond the outsiders' own (each injecting writer with the reader of its topic).
  [[nodiscard]] int matched() const {
    int k = clock_.matched() + done_.matched() + command_.matched() + health_.matched() + state_.matched() +
            estimates_.matched() + plan_.matched();
    for (const auto& r : telemetry_) k += r.matched();
    for (const auto& r : truth_) k += r.matched();
    if (w_clock_) {
      k += w_clock_->matched() + w_command_->matched() + w_done_->matched() + w_telemetry_->matched() + w_truth_->matched() +
           w_state_->matched();
      k -= 2 * kInjected;
    }
    return k;
  }

 private:
  static constexpr std::int64_t kFar = 1000000;  ///< steps of the injected reports
  static constexpr int kInjected = 6;            ///< topics written to
  template <class R, class Ours>
  static std::size_t count(R& r, Ours ours) {
    std::vector<typename R::Data> got;
    r.take(got);
    return static_cast<std::size_t>(std::count_if(got.begin(), got.end(), [&](const auto& x) { return !ours(x); }));
  }
  std::map<std::string, std::size_t> totals_;
  transport::Topics t_;
  transport::Participant p_;
  transport::Participant w_;
  transport::Reader<um::ClockTickPubSubType> clock_;
  transport::Reader<um::StepDonePubSubType> done_;
  transport::Reader<um::MissionCommandPubSubType> command_;
  transport::Reader<um::ProcessHealthPubSubType> health_;
  transport::Reader<um::RelayStatePubSubType> state_;
  transport::Reader<um::TrackerEstimatePubSubType> estimates_;
  transport::Reader<um::RelayPlanPubSubType> plan_;
  std::vector<transport::Reader<TelemetryPubSub>> telemetry_;
  std::vector<transport::Reader<um::SimTruthPubSubType>> truth_;
  std::optional<transport::Writer<um::ClockTickPubSubType>> w_clock_;
  std::optional<transport::Writer<um::MissionCommandPubSubType>> w_command_;
  std::optional<transport::Writer<um::StepDonePubSubType>> w_done_;
  std::optional<transport::Writer<TelemetryPubSub>> w_telemetry_;
  std::optional<transport::Writer<um::SimTruthPubSubType>> w_truth_;
  std::optional<transport::Writer<um::RelayStatePubSubType>> w_state_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Mission-level security tests. Until the start probes (docs/security.md, "Known
// limits") Fast DDS 2.9.1 lost a stream in some secure starts and these were disabled.
TEST_CASE("security: a secure mission flies the insecure trace, and a participant without an identity reads nothing and injects nothing on any topic",
          "[services][security][security-mission]") {
  const auto dir = fresh_dir("security");
  const auto fleet = make_fleet(dir);
  // The control first: the same outsider next to a mission without security reads
  // tracker 1's telemetry, and its samples reach the relay's gate (wrong id: rejected).
  {
    const auto plain = dir / "plain";
    fs::create_directories(plain);
    const std::string m = mission_yaml(plain, domain::secure_plain_mission, 100);
    Outsider reads(domain::secure_plain_mission, false);
    transport::Participant outsider({domain::secure_plain_mission, "outsider-writer", qos_file(), "", {}, {}});
    auto writer = outsider.writer<TelemetryPubSub>(transport::Topics().telemetry(2), transport::kTelemetryQos);
    Injector inject(writer, 9);
    Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (plain / "launch.log").string());
    const int rc = reads.fly(launch);
    inject.stop();
    const auto got = reads.read();
    INFO(launch.log());
    REQUIRE(rc == 0);
    // Every topic the mission writes is readable without security (commands: none sent).
    for (const auto& [topic, n] : got) {
      INFO(topic);
      if (topic != "command") REQUIRE(n > 0);
    }
    REQUIRE(got.at("tracker1/telemetry") >= 16);  // at least the writer's TRANSIENT_LOCAL history
    REQUIRE_THAT(slurp(plain / "out" / "relay_samples.csv"), Contains("0,rejected_unknown_id,"));
  }
  // Secure: a reader on every topic, a writer on every topic a process reads (a last
  // tick, ABORT, step reports, telemetry, truth, a relay state): nothing read, nothing
  // delivered (the mission flies its trace with status 0), nothing matched.
  const std::string m = mission_yaml(dir, domain::secure_mission, 300, "  security: security\n");
  Outsider outsider(domain::secure_mission, true);
  Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (dir / "launch.log").string());
  const int rc = outsider.fly(launch);
  outsider.stop();
  const auto got = outsider.read();
  const std::string log = launch.log();
  INFO(log);
  REQUIRE(rc == 0);
  for (const char* who : {"clock", "recorder", "relay", "tracker1", "tracker2", "tracker3"}) {
    REQUIRE_THAT(log, Contains(std::string("DDS Security on: identity ") + who + " (CN=" + who + ",O=uavrelay)"));
  }
  CHECK(outsider.matched() == 0);
  for (const auto& [topic, n] : got) {
    INFO(topic);
    REQUIRE(n == 0);
  }
  REQUIRE_THAT(log, Contains("telemetry samples rejected by the relay: 0"));
  REQUIRE(slurp(dir / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(m));
}

// What an eavesdropper on the network sees (issue 31): tcpdump captures every UDP
// datagram of the mission's DDS domain (its RTPS port range, RTPS spec 9.6.1.1: 7400 +
// 250 d .. + 249) while the paper mission flies, without and with security. Known
// plaintext: tracker 1's true x at step 40 as the 8 bytes of its double (SimTruth's
// position_m[0]) and the topic names in discovery. Without security all are on the
// wire; with it (data, metadata and discovery encrypted: configs/security/make-certs)
// the position is not, nor is rt/relay/state, and rt/tracker1/telemetry appears only
// inside <topic> elements: the signed, unencrypted permissions documents that DDS
// Security's authentication handshake carries (docs/security.md, "On the wire").
TEST_CASE("security: on the wire, a tracker's position and the topic names are plaintext without security, and with it the position is absent and topic names only in the signed permissions",
          "[services][security][security-mission]") {
  if (std::system("command -v tcpdump > /dev/null") != 0) UAVRELAY_SKIP("tcpdump is not installed (scripts/bootstrap installs it)");
  if (::geteuid() != 0) UAVRELAY_SKIP("capturing packets needs root");
  const auto dir = fresh_dir("security-wire");
  (void)make_fleet(dir);
  const int d = domain::security_wire;
  const std::string ports = std::to_string(7400 + 250 * d) + "-" + std::to_string(7400 + 250 * d + 249);
  const auto capture = [&](const std::string& name, const std::string& extra) {
    const fs::path run = dir / name;
    fs::create_directories(run);
    const std::string mission = mission_yaml(run, d, 100, extra);
    const fs::path pcap = run / "wire.pcap";
    // Packets *to* the domain's ports (every RTPS locator of domain d is in its range).
    // Not "portrange" alone: that also matches packets of other tests' domains whose
    // ephemeral *source* port falls in this range (domain 167's is 49150-49399, inside
    // Linux's ephemeral ports), which twice put another mission's plaintext truth in the
    // secure capture and once permissions XML in the plain one.
    Process dump({"/usr/bin/tcpdump", "-i", "any", "-U", "-n", "-s", "0", "-w", pcap.string(), "udp", "dst", "portrange", ports},
                 (run / "tcpdump.log").string());
    REQUIRE(eventually([&] { return dump.log().find("listening on") != std::string::npos || !dump.running(); }, 30));
    REQUIRE(dump.running());
    Process launch({bin("uavrelay-launch"), mission, "--no-plots"}, (run / "launch.log").string());
    const int rc = launch.wait(240);
    INFO(launch.log());
    REQUIRE(rc == 0);
    dump.signal(SIGINT);
    REQUIRE(dump.wait(30) == 0);
    INFO(dump.log());
    return std::make_pair(slurp(pcap), mission);
  };
  const auto [plain, plain_mission] = capture("plain", "");
  const auto [secure, secure_mission] = capture("secure", "  security: " + (dir / "security").string() + "\n");
  // Tracker 1's truth at step 40: the trajectory's, as the tracker publishes it.
  const auto mc = config::load_mission(plain_mission);
  const auto trajs = config::build_trajectories(mc.scenario);
  const auto& traj = *std::find_if(trajs.begin(), trajs.end(), [&](const auto& t) { return t.name == mc.scenario_id; });
  const double x = traj.positions_at(40).at(0).x();
  std::string x_bytes(sizeof x, '\0');
  std::memcpy(x_bytes.data(), &x, sizeof x);
  const auto occurrences = [](const std::string& hay, const std::string& needle) {
    long n = 0;
    for (auto at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) ++n;
    return n;
  };
  const std::string topic = "rt/tracker1/telemetry";
  INFO("capture sizes: " << plain.size() << " B plain, " << secure.size() << " B secure");
  REQUIRE(plain.size() > 100000);
  REQUIRE(secure.size() > plain.size() / 2);  // the secure run was captured as fully
  REQUIRE(occurrences(plain, x_bytes) > 0);
  REQUIRE(occurrences(plain, topic) > 0);
  REQUIRE(occurrences(plain, "rt/relay/state") > 0);
  REQUIRE(occurrences(plain, "<topic>") == 0);  // no permissions without security
  REQUIRE(occurrences(secure, x_bytes) == 0);
  REQUIRE(occurrences(secure, "rt/relay/state") == 0);  // (the permissions grant it as rt/relay*/*)
  REQUIRE(occurrences(secure, topic) > 0);
  REQUIRE(occurrences(secure, topic) == occurrences(secure, "<topic>" + topic + "</topic>"));
}

TEST_CASE("security: two relays, each with its own identity, fly the insecure trace, and relay 2 cannot publish relay 1's plan",
          "[services][security][fleet]") {
  const auto dir = fresh_dir("security-relays");
  const auto fleet = make_fleet(dir, "security", "--relays 2");
  {
    using PlanPubSub = uavrelay_msgs::msg::RelayPlanPubSubType;
    transport::Participant relay2({domain::secure_two_relays, "impostor-relay", qos_file(), "", {}, security_of(fleet, "relay2")});
    REQUIRE_THROWS_WITH(relay2.writer<PlanPubSub>(transport::Topics().relay_plan("relay1"), transport::kRelayOutputQos),
                        Contains("cannot create writer on rt/relay1/plan"));
    REQUIRE_NOTHROW(relay2.writer<PlanPubSub>(transport::Topics().relay_plan("relay2"), transport::kRelayOutputQos));
  }
  const std::string m = mission_yaml(dir, domain::secure_two_relays, 200, "  relays: 2\n  security: security\n", "bridge", 2, 5);
  Process launch({bin("uavrelay-launch"), m, "--no-plots"}, (dir / "launch.log").string());
  const int rc = launch.wait(240);
  const std::string log = launch.log();
  INFO(log);
  REQUIRE(rc == 0);
  for (const char* who : {"relay1", "relay2", "recorder", "clock"}) {
    REQUIRE_THAT(log, Contains(std::string("DDS Security on: identity ") + who + " (CN=" + who + ",O=uavrelay)"));
  }
  REQUIRE(slurp(dir / "out" / "traces" / "5_100_bridge_F2_K2.csv") == in_process_trace(m));
}

TEST_CASE("security: a process whose protocol endpoints stay unmatched before the start rejoins with a fresh participant, same pid, at most 3 times",
          "[services][security]") {
  // The Fast DDS 2.9.1 secure start race (docs/security.md) cannot be provoked at will;
  // a peer that is not there leaves the same trace: tracker 1 alone on a secure
  // mission (no relay reads its telemetry, no recorder its truth, no clock ticks).
  const auto dir = fresh_dir("rejoin");
  make_fleet(dir);
  Swarm s{mission_yaml(dir, domain::secure_start_rejoin, 100, "  security: security\n"), dir, {}, {}};
  s.tracker(1);
  Process& t = *s.by_name["tracker1"];
  const pid_t pid = t.pid();
  REQUIRE(eventually([&] { return t.log().find("after 3 fresh participants: waiting on") != std::string::npos; }, 180));
  const std::string log = t.log();
  INFO(log);
  for (int k = 1; k <= 3; ++k) {
    REQUIRE_THAT(log, Contains("rt/tracker1/telemetry: 0 of 1 peers matched for 10 s: rejoining with a fresh participant, " +
                               std::to_string(k) + " of 3"));
  }
  // Four participants, one after the other, in the same process (the launcher and
  // systemd see one pid that never exited).
  std::size_t joins = 0;
  for (auto at = log.find("DDS Security on: identity tracker1"); at != std::string::npos;
       at = log.find("DDS Security on: identity tracker1", at + 1)) {
    ++joins;
  }
  REQUIRE(joins == 4);
  REQUIRE(t.pid() == pid);
  REQUIRE(::kill(pid, 0) == 0);
  t.signal(SIGTERM);
  REQUIRE(t.wait(30) == 143);
}

// Tracker 2's permissions widened to tracker 3's telemetry, signed by `signer`.
std::string widened_permissions(const fs::path& dir, const fs::path& fleet, const fs::path& signer, const fs::path& key,
                                const std::string& name) {
  const std::string xml = (dir / "widened.xml").string();
  run_shell("sed -e 's|<topic>rt/tracker2/telemetry</topic>|&<topic>rt/tracker3/telemetry</topic>|' " +
            (fleet / "tracker2" / "permissions.xml").string() + " > " + xml + " && grep -q rt/tracker3/telemetry " + xml);
  const std::string out = (dir / name).string();
  run_shell("openssl smime -sign -text -in " + xml + " -out " + out + " -signer " + signer.string() + " -inkey " + key.string());
  return out;
}

TEST_CASE("security: tracker 2's identity cannot publish tracker 3's telemetry, not with permissions it signed itself either",
          "[services][security]") {
  const auto dir = fresh_dir("impostor");
  const auto fleet = make_fleet(dir);
  // 1. Its own, valid permissions: the middleware refuses the writer.
  {
    transport::Participant tracker2({domain::secure_impostor_telemetry, "impostor-1", qos_file(), "", {}, security_of(fleet, "tracker2")});
    REQUIRE_THROWS_WITH(tracker2.writer<TelemetryPubSub>(transport::Topics().telemetry(3), transport::kTelemetryQos),
                        Contains("cannot create writer on rt/tracker3/telemetry"));
    // ... while its own topic is allowed (the refusal is the permissions, not the setup).
    REQUIRE_NOTHROW(tracker2.writer<TelemetryPubSub>(transport::Topics().telemetry(2), transport::kTelemetryQos));
  }
  // 2. Permissions it signed with its own key: refused before joining, by our check and
  //    by Fast DDS (the permissions CA did not sign them).
  auto sec = security_of(fleet, "tracker2");
  sec.permissions = widened_permissions(dir, fleet, fleet / "tracker2" / "cert.pem", fleet / "tracker2" / "key.pem",
                                        "self-signed.p7s");
  const auto problems = security::check_identity(
      security::IdentityFiles{sec.identity_ca, sec.certificate, sec.private_key, sec.permissions_ca, sec.governance,
                              sec.permissions},
      std::time(nullptr));
  REQUIRE(problems.size() == 1);
  REQUIRE_THAT(problems[0].what, Contains("not signed by the permissions CA"));
  REQUIRE_THROWS_WITH(transport::Participant({domain::secure_impostor_telemetry, "impostor-2", qos_file(), "", {}, sec}), Contains("DDS Security refused"));
}

TEST_CASE("security: with a permissions CA of its own, tracker 2's identity joins but nothing it writes on tracker 3's topic is delivered",
          "[services][security][security-mission]") {
  const auto dir = fresh_dir("impostor-ca");
  const auto fleet = make_fleet(dir);
  const auto own = make_fleet(dir, "own-ca");  // the impostor's own CAs
  const std::string m = mission_yaml(dir, domain::secure_own_permissions_ca, 300, "  security: security\n");
  Process launch({bin("uavrelay-launch"), m, "--no-plots", "--child-args", "clock=--max-steps-per-s 60"},
                 (dir / "launch.log").string());
  REQUIRE(eventually([&] { return launch.log().find("participants ready") != std::string::npos; }, 60));
  // Its local checks pass (it trusts its own permissions CA); no participant of the
  // mission accepts permissions that CA signed.
  auto sec = security_of(fleet, "tracker2");
  sec.permissions_ca = (own / "ca" / "permissions_ca.pem").string();
  sec.governance = (own / "governance.p7s").string();
  sec.permissions = widened_permissions(dir, fleet, own / "ca" / "permissions_ca.pem",
                                        own / "private" / "permissions_ca" / "key.pem", "own-ca-signed.p7s");
  transport::Participant impostor({domain::secure_own_permissions_ca, "impostor-3", qos_file(), "", {}, sec});
  auto writer = impostor.writer<TelemetryPubSub>(transport::Topics().telemetry(3), transport::kTelemetryQos);
  Injector inject(writer, 3);
  const int rc = launch.wait(240);
  inject.stop();
  const std::string log = launch.log();
  INFO(log);
  REQUIRE(rc == 0);
  CHECK(writer.matched() == 0);
  REQUIRE_THAT(log, Contains("telemetry samples rejected by the relay: 0"));
  REQUIRE(slurp(dir / "out" / "traces" / "1_100_hybrid_F4.csv") == in_process_trace(m));
}

TEST_CASE("security: an expired or wrongly signed certificate is refused at start with the file and the reason",
          "[services][security]") {
  const auto dir = fresh_dir("badcert");
  const auto fleet = make_fleet(dir);
  const std::string m = mission_yaml(dir, domain::secure_bad_certificate, 50, "  security: security\n");
  // Tracker 3's identity expired; the relay's certificate signed by another fleet's CA.
  make_fleet(dir, "security", "--only tracker3 --start 2020-01-01 --end 2020-02-01");
  const auto other = make_fleet(dir, "other");
  fs::copy_file(other / "relay" / "cert.pem", fleet / "relay" / "cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(other / "relay" / "key.pem", fleet / "relay" / "key.pem", fs::copy_options::overwrite_existing);
  Process tracker({bin("uavrelay-tracker"), "--id", "3", "--config", m}, (dir / "tracker3.log").string());
  REQUIRE(tracker.wait(60) == 2);
  REQUIRE_THAT(tracker.log(), Contains("identity 'tracker3'"));
  REQUIRE_THAT(tracker.log(), Contains((fleet / "tracker3" / "cert.pem").string() + ": expired on 2020-02-01 00:00:00 UTC"));
  Process relay({bin("uavrelay-relay"), "--config", m}, (dir / "relay.log").string());
  REQUIRE(relay.wait(60) == 2);
  REQUIRE_THAT(relay.log(), Contains((fleet / "relay" / "cert.pem").string() + ": not signed by the identity CA"));
  // Fast DDS itself refuses the expired identity too (our check bypassed).
  auto sec = security_of(fleet, "tracker1");
  sec.certificate = (fleet / "tracker3" / "cert.pem").string();
  sec.private_key = (fleet / "tracker3" / "key.pem").string();
  REQUIRE_THROWS_WITH(transport::Participant({domain::secure_bad_certificate, "expired", qos_file(), "", {}, sec}), Contains("DDS Security refused"));
}

// Rows and summaries are written through DurableFile: a failed fsync is an error that
// names the file, never a silent loss. A FIFO is a real file whose fsync fails
// (EINVAL: a pipe cannot be made durable), so no fault injection is needed.
TEST_CASE("durable files: a failed fsync names the file, at the periodic sync and at close", "[services][durable]") {
  const auto dir = fresh_dir("durable");
  const std::string fifo = (dir / "rows.fifo").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // so the writer's open does not block
  REQUIRE(reader >= 0);
  {
    services::DurableFile f(fifo, 2);
    f.write_line("step,x");  // reaches the kernel; no sync yet
    try {
      f.write_line("0,1");  // the second line: the periodic fsync
      FAIL("a failed fsync went unreported");
    } catch (const std::runtime_error& e) {
      REQUIRE_THAT(e.what(), Contains("cannot make " + fifo + " durable (fsync)"));
    }
  }
  {
    services::DurableFile f(fifo, 1000);
    f.write_line("step,x");
    REQUIRE_THROWS_WITH(f.close(), Contains("cannot make " + fifo + " durable (fsync)"));
    f.close();  // closed once: a second close is a no-op
  }
  ::close(reader);
  // A regular file: every line there, at close.
  const std::string path = (dir / "rows.csv").string();
  services::DurableFile ok(path, 2);
  for (int i = 0; i < 5; ++i) ok.write_line(std::to_string(i));
  ok.close();
  REQUIRE(slurp(path) == "0\n1\n2\n3\n4\n");
}

TEST_CASE("a QoS profiles file Fast DDS cannot load is a configuration error (status 2), not a failure",
          "[services][errors]") {
  const auto dir = fresh_dir("badqos");
  std::ofstream(dir / "qos.xml") << "<dds><profiles><participant profile_name=";  // cut short
  const std::string m = mission_yaml(dir, domain::qos_unloadable, 10, "  qos_file: qos.xml\n");
  Process tracker({bin("uavrelay-tracker"), "--id", "1", "--config", m}, (dir / "tracker.log").string());
  REQUIRE(tracker.wait(60) == 2);
  REQUIRE_THAT(tracker.log(), Contains("cannot load QoS profiles from " + (dir / "qos.xml").string()));
}

namespace {
// A lockstep mission of the random fleet in `scenario_file` (32 or 64 trackers), 300
// steps, flown by uavrelay-launch: every step complete, nobody declared silent, the
// in-process trace. Returns the launch's log for what differs between the sizes.
std::string fly_swarm(const std::string& name, const std::string& scenario_file, int domain_id) {
  const auto dir = fresh_dir(name);
  const auto path = (dir / "mission.yaml").string();
  std::ofstream(path) << "mission:\n  scenario_file: " << UAVRELAY_SOURCE_DIR << "/configs/scenarios/" << scenario_file << "\n"
                      << "  scenario: \"1\"\n  range_km: 100\n  algorithm: single-hop\n  horizon: 1\n  seed: 1\n  steps: 300\n"
                      << "  time: lockstep\n  domain_id: " << domain_id << "\n  lease_s: 2.0\n"
                      << "  out: " << (dir / "out").string() << "\n";
  Process launch({bin("uavrelay-launch"), path, "--no-plots"}, (dir / "launch.log").string());
  const int rc = launch.wait(600);
  const std::string log = launch.log();
  INFO(log.substr(log.size() > 6000 ? log.size() - 6000 : 0));
  REQUIRE(rc == 0);
  REQUIRE_THAT(log, !Contains("going on without it"));
  REQUIRE_THAT(log, !Contains("recorded incomplete"));
  REQUIRE_THAT(log, Contains("300 of 300 steps recorded (0 incomplete"));
  const fs::path trace = dir / "out" / "traces" / "1_100_single-hop_F1.csv";
  REQUIRE(count_lines(trace) == 301);
  REQUIRE(slurp(trace) == in_process_trace(path));
  return log;
}
}  // namespace

// Many hosts (issue #34, item 3): 64 tracker processes spread over four network
// namespaces on one switch (16 each; the discovery server, clock, recorder and relay
// in host 1), multicast dropped by nft in every host, discovery through the Fast DDS
// discovery server only. Every row complete, nobody declared silent, the in-process
// trace; the time until every participant was ready (the clock's line) is printed for
// docs/performance.md. Hidden ([.multihost64]): its own ctest entry, alone, release only.
TEST_CASE("many hosts: 64 trackers over four network namespaces without multicast fly every step complete through the discovery server",
          "[.multihost64]") {
  if (!can_make_namespaces()) UAVRELAY_SKIP(kNeedsNamespaces);
  Hub hub(static_cast<int>(getpid() % 200) + 20, 4);
  INFO("setup failed at: " << hub.failed);
  REQUIRE(hub.ok);
  const auto dir = fresh_dir("multihost-64");
  const auto m = (dir / "mission.yaml").string();
  std::ofstream(m) << "mission:\n  scenario_file: " << UAVRELAY_SOURCE_DIR << "/configs/scenarios/sixty-four-trackers.yaml\n"
                   << "  scenario: \"1\"\n  range_km: 100\n  algorithm: single-hop\n  horizon: 1\n  seed: 1\n  steps: 300\n"
                   << "  time: lockstep\n  domain_id: " << domain::many_hosts_64 << "\n  lease_s: 2.0\n"
                   << "  out: " << (dir / "out").string() << "\n";
  const std::string server = hub.addresses[0] + ":11811";
  std::vector<std::unique_ptr<Process>> procs;
  const auto in = [&](std::size_t host, std::vector<std::string> argv, const std::string& log) {
    argv.insert(argv.begin(), {"/sbin/ip", "netns", "exec", hub.hosts[host]});
    procs.push_back(std::make_unique<Process>(argv, (dir / log).string()));
    return procs.back().get();
  };
  const auto with = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), {"--discovery-server", server});
    return argv;
  };
  in(0, {"fast-discovery-server", "-i", "0", "-l", hub.addresses[0], "-p", "11811"}, "server.log");
  Process* recorder = in(0, with({bin("uavrelay-recorder"), "--config", m}), "recorder.log");
  Process* relay = in(0, with({bin("uavrelay-relay"), "--config", m}), "relay.log");
  std::vector<Process*> trackers;
  for (int id = 1; id <= 64; ++id) {
    trackers.push_back(in(static_cast<std::size_t>((id - 1) % 4), with({bin("uavrelay-tracker"), "--id", std::to_string(id), "--config", m}),
                          "tracker" + std::to_string(id) + ".log"));
  }
  Process* clock = in(0, with({bin("uavrelay-clock"), "--config", m, "--startup-timeout-s", "240"}), "clock.log");
  const int clock_rc = clock->wait(900);
  const std::string clog = clock->log();
  INFO(clog.substr(clog.size() > 6000 ? clog.size() - 6000 : 0));
  REQUIRE(clock_rc == 0);
  REQUIRE(recorder->wait(60) == 0);
  REQUIRE(relay->wait(60) == 0);
  for (auto* t : trackers) REQUIRE(t->wait(60) == 0);
  REQUIRE_THAT(clog, !Contains("going on without it"));
  // Nothing crossed by multicast: every host's nft dropped announcements, and nobody
  // found anybody but through the server.
  for (std::size_t i = 0; i < hub.hosts.size(); ++i) REQUIRE(hub.dropped(i) > 0);
  REQUIRE_THAT(slurp(dir / "relay.log"), Contains("discovery: server (" + server + "), no multicast"));
  const auto ready = clog.find("66 participants ready after ");
  REQUIRE(ready != std::string::npos);
  std::cout << "many hosts, 64 trackers over 4 namespaces: " << clog.substr(ready, clog.find(';', ready) - ready) << "\n";
  const fs::path trace = dir / "out" / "traces" / "1_100_single-hop_F1.csv";
  REQUIRE(count_lines(trace) == 301);
  REQUIRE(slurp(trace) == in_process_trace(m));
  REQUIRE(summary_of(dir / "out").totals.incomplete_steps == 0);
}

// More participants on one host and domain than the RTPS port mapping leaves (issue #34,
// item 3): mission A (64 trackers, namespace alpha, its own discovery server, waiting
// for START) holds 67 of the domain's ports; mission B (64 more, namespace bravo) on the
// same domain cannot get one for each of its processes. Without the check Fast DDS ran
// the last ones deaf (hearing discovery, never answered) and B hung until its clock's
// start-up limit; now the first of them refuses to start (status 2) naming the domain
// and the cause, and B's launcher stops B. A is untouched and then flies. Deterministic:
// B starts once A waits for START (67 + 67 participants > the ~100 that fit). Hidden
// ([.portmap]): its own ctest entry, alone, release pass only (about 140 processes).
TEST_CASE("port mapping: a second 64-tracker mission on the host and domain is refused with the cause and the first flies on",
          "[.portmap]") {
  const auto dir = fresh_dir("portmap");
  const auto a = dir / "a", b = dir / "b";
  fs::create_directories(a), fs::create_directories(b);
  int port = 0;
  {  // a free port for A's discovery server, so that uavrelay-ctl reaches A through it
    const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    REQUIRE(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
    REQUIRE(::getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &len) == 0);
    port = ntohs(addr.sin_port);
    ::close(sock);
  }
  const auto mission = [&](const fs::path& d, const std::string& extra) {
    const auto path = (d / "mission.yaml").string();
    std::ofstream(path) << "mission:\n  scenario_file: " << UAVRELAY_SOURCE_DIR << "/configs/scenarios/sixty-four-trackers.yaml\n"
                        << "  scenario: \"1\"\n  range_km: 100\n  algorithm: single-hop\n  horizon: 1\n  seed: 1\n  steps: 100\n"
                        << "  time: lockstep\n  domain_id: " << domain::port_mapping_refused << "\n  lease_s: 2.0\n" << extra
                        << "  out: " << (d / "out").string() << "\n";
    return path;
  };
  const auto ma = mission(a, "  namespace: alpha\n  start: command\n  discovery: server\n  discovery_servers: [\"127.0.0.1:" +
                                 std::to_string(port) + "\"]\n");
  const auto mb = mission(b, "  namespace: bravo\n");
  Process first({bin("uavrelay-launch"), ma, "--no-plots", "--start-discovery-server"}, (a / "launch.log").string());
  REQUIRE(eventually([&] { return first.log().find("waiting for a START command") != std::string::npos; }, 300));
  Process second({bin("uavrelay-launch"), mb, "--no-plots"}, (b / "launch.log").string());
  const int second_rc = second.wait(300);
  INFO(second.log().substr(second.log().size() > 6000 ? second.log().size() - 6000 : 0));
  REQUIRE(second_rc == 2);
  REQUIRE_THAT(second.log(), Contains("got no RTPS unicast port on DDS domain " + std::to_string(domain::port_mapping_refused)));
  REQUIRE_THAT(second.log(), Contains("fly the other mission on another domain_id"));
  REQUIRE_THAT(second.log(), Contains("refused to start (exit 2"));
  // A never noticed: START, and it flies every step complete.
  REQUIRE(ctl(ma, {"start"}, a / "start.log") == 0);
  const int first_rc = first.wait(300);
  INFO(first.log().substr(first.log().size() > 6000 ? first.log().size() - 6000 : 0));
  REQUIRE(first_rc == 0);
  REQUIRE_THAT(first.log(), Contains("100 of 100 steps recorded (0 incomplete"));
}

// The largest swarm with multicast discovery: 32 tracker processes, the relay, the
// recorder and the clock (35 participants) in lockstep with the default window of 3.
// Before the shared topics' histories followed the fleet (mission::shared_histories)
// this mission stalled: 102 step reports and 96 estimates in flight overflowed
// histories of 64, the clock declared trackers silent every few steps and rows were
// recorded incomplete. Hidden from the discovered tests ([.]): its own ctest entry
// (tests/CMakeLists.txt) runs it alone, in the release pass only. Lease 2 s.
TEST_CASE("swarm scale: 32 tracker processes in lockstep fly every step complete with nobody declared silent and the in-process trace",
          "[.scale]") {
  const std::string log = fly_swarm("scale-32", "thirty-two-trackers.yaml", domain::scale_32_trackers);
  REQUIRE_THAT(log, !Contains("discovery through a server"));  // 32: multicast, as the mission says
}

// 64 tracker processes (67 participants): above 32 trackers the launch discovers through
// a discovery server of its own (multicast discovery is quadratic: at 64 it took 38-60 s
// to start on two cores, sometimes past the clock's 60 s start-up limit). Hidden ([.]),
// its own ctest entry, alone, release pass only.
TEST_CASE("swarm scale: 64 tracker processes in lockstep through the launch's discovery server fly every step complete and the in-process trace",
          "[.scale]") {
  const std::string log = fly_swarm("scale-64", "sixty-four-trackers.yaml", domain::scale_64_trackers);
  REQUIRE_THAT(log, Contains("launch: 64 trackers: discovery through a server of this launch's own on 127.0.0.1:"));
  REQUIRE_THAT(log, Contains("66 participants ready"));
}

// mission.link: low_bandwidth (issue #34, item 2): the participant announces itself every
// 5 s within a lease of 20 s, AUTOMATIC liveliness is asserted every 5 s within 10 s on
// writers and readers (a profile's infinite lease stays infinite), reliable writers
// heartbeat every 0.5 s; everything else is the profile's. The lan link changes nothing.
TEST_CASE("link settings: the low-bandwidth link slows announcements, liveliness and heartbeats, and nothing else",
          "[services][transport]") {
  namespace um = uavrelay_msgs::msg;
  const transport::Topics t;
  transport::Participant lan({domain::link_settings, "link-lan", qos_file(), "", {}, {}, 0, transport::link_settings(false)});
  transport::Participant low({domain::link_settings, "link-low", qos_file(), "", {}, {}, 0, transport::link_settings(true)});
  REQUIRE(low.raw()->get_qos().wire_protocol().builtin.discovery_config.leaseDuration.seconds == 20);
  REQUIRE(low.raw()->get_qos().wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod.seconds == 5);
  REQUIRE(lan.raw()->get_qos().wire_protocol().builtin.discovery_config.leaseDuration.seconds == 3);  // the profile's
  auto w_lan = lan.writer<TelemetryPubSub>(t.telemetry(1), transport::kTelemetryQos);
  auto w_low = low.writer<TelemetryPubSub>(t.telemetry(2), transport::kTelemetryQos);
  const auto& ql = w_lan.raw()->get_qos();
  const auto& qw = w_low.raw()->get_qos();
  CHECK(ql.liveliness().lease_duration.seconds == 2);
  CHECK(qw.liveliness().lease_duration.seconds == 10);
  CHECK(qw.liveliness().announcement_period.seconds == 5);
  CHECK(ql.reliable_writer_qos().times.heartbeatPeriod.nanosec == 50000000u);
  CHECK(qw.reliable_writer_qos().times.heartbeatPeriod.seconds == 0);
  CHECK(qw.reliable_writer_qos().times.heartbeatPeriod.nanosec == 500000000u);
  CHECK(qw.history().depth == ql.history().depth);          // the rest is the profile's
  CHECK(qw.durability().kind == ql.durability().kind);
  auto r_low = low.reader<TelemetryPubSub>(t.telemetry(1), transport::kTelemetryQos);
  CHECK(r_low.raw()->get_qos().liveliness().lease_duration.seconds == 10);
  auto plan_low = low.writer<um::RelayPlanPubSubType>(t.relay_plan(), transport::kRelayOutputQos);
  CHECK(plan_low.raw()->get_qos().liveliness().lease_duration == eprosima::fastrtps::c_TimeInfinite);  // none asked: none
  // How long a service stays before it leaves (services::finish): two of these, the
  // heartbeat of the writers that send none with their data.
  CHECK(lan.heartbeat_period() == std::chrono::milliseconds(50));
  CHECK(low.heartbeat_period() == std::chrono::milliseconds(500));
}

TEST_CASE("UDP receive buffers: a fleet's request above net.core.rmem_max is said, one within it is not",
          "[services][transport]") {
  long long rmem_max = 0;
  std::ifstream("/proc/sys/net/core/rmem_max") >> rmem_max;
  REQUIRE(rmem_max > 0);
  const int within = static_cast<int>(std::min<long long>(rmem_max, 1 << 20));
  transport::Participant fits({domain::socket_buffers, "buffers-fit", qos_file(), "", {}, {}, within});
  CHECK(fits.warnings().empty());
  const int beyond = static_cast<int>(std::min<long long>(rmem_max * 2, 1LL << 30));
  REQUIRE(beyond > rmem_max);
  transport::Participant refused({domain::socket_buffers, "buffers-refused", qos_file(), "", {}, {}, beyond});
  REQUIRE(refused.warnings().size() == 1);
  CHECK_THAT(refused.warnings()[0], Contains("needs " + std::to_string(beyond) + " bytes per socket") &&
                                         Contains("at most " + std::to_string(rmem_max) + " (net.core.rmem_max)"));
  // A fleet of 16 trackers asks for nothing; 64 for 32 KiB per participant.
  CHECK(mission::udp_receive_buffer_bytes({16, 1, false, 3}) == 0);
  CHECK(mission::udp_receive_buffer_bytes({64, 1, false, 3}) == 67 * 32 * 1024);
}

// A reader outside the mission, in a process of its own (as rosbag2 records a mission):
// every data topic of a three-tracker mission, reliable, with readers deep enough to hold
// the whole mission, so that what it misses is what never reached it. The test stops and
// continues it (SIGSTOP, SIGCONT) so that it falls behind the lockstep mission. It counts
// the distinct (topic, step, tracker) samples it got and prints them once the last tick
// came and nothing more arrives.
TEST_CASE("observer reader (started by the observer tests)", "[.observer-reader]") {
  namespace um = uavrelay_msgs::msg;
  const char* domain = std::getenv("UAVRELAY_OBSERVER_DOMAIN");
  REQUIRE(domain != nullptr);
  transport::Participant p({std::atoi(domain), "rosbag2-like-observer", qos_file(), "", {}, {}});
  const transport::Topics t;
  const transport::History deep{5000};
  transport::WaitLoop loop;
  auto clock = p.reader<um::ClockTickPubSubType>(t.clock(), transport::kClockQos, deep);
  auto state = p.reader<um::RelayStatePubSubType>(t.relay_state(), transport::kRelayStateQos, deep);
  auto estimates = p.reader<um::TrackerEstimatePubSubType>(t.relay_estimates(), transport::kRelayOutputQos, deep);
  auto plan = p.reader<um::RelayPlanPubSubType>(t.relay_plan(), transport::kRelayOutputQos, deep);
  std::vector<transport::Reader<TelemetryPubSub>> telemetry;
  std::vector<transport::Reader<um::SimTruthPubSubType>> truth;
  for (std::uint32_t id = 1; id <= 3; ++id) {
    telemetry.push_back(p.reader<TelemetryPubSub>(t.telemetry(id), transport::kTelemetryQos, deep));
    truth.push_back(p.reader<um::SimTruthPubSubType>(t.truth(id), transport::kTelemetryQos, deep));
  }
  auto done = p.reader<um::StepDonePubSubType>(t.step_done(), transport::kStepDoneQos, deep);
  auto health = p.reader<um::ProcessHealthPubSubType>(t.health(), transport::kHealthQos, deep);
  loop.attach(clock);
  std::map<std::string, std::set<std::pair<std::int64_t, std::uint32_t>>> got;
  const auto keep = [&](auto& reader, const std::string& topic, auto id_of) {
    std::vector<typename std::remove_reference_t<decltype(reader)>::Data> xs;
    reader.take(xs);
    for (const auto& x : xs) got[topic].insert({x.step(), id_of(x)});
    return xs.size();
  };
  bool last = false;
  auto quiet_since = std::chrono::steady_clock::now();
  std::cout << "observer ready" << std::endl;
  while (!last || std::chrono::steady_clock::now() - quiet_since < std::chrono::seconds(2)) {
    loop.wait(std::chrono::milliseconds(50));
    std::size_t n = 0;
    std::vector<um::ClockTick> ticks;
    clock.take(ticks);
    for (const auto& x : ticks) {
      got["clock"].insert({x.step(), 0});
      last = last || x.last();
    }
    n += ticks.size();
    n += keep(state, "relay/state", [](const auto&) { return 0u; });
    n += keep(estimates, "relay/estimates", [](const auto& x) { return x.uav_id(); });
    n += keep(plan, "relay/plan", [](const auto&) { return 0u; });
    // Step reports by who and which step: the five step reporters, steps 0..299 (and -1: ready).
    std::vector<um::StepDone> reports;
    done.take(reports);
    for (const auto& x : reports) {
      if (x.step() >= 0) got["step_done"].insert({x.step(), static_cast<std::uint32_t>(std::hash<std::string>{}(x.participant()))});
    }
    n += reports.size();
    std::vector<um::ProcessHealth> hs;
    health.take(hs);  // (periodic: read, not counted)
    n += hs.size();
    for (std::size_t i = 0; i < 3; ++i) {
      n += keep(telemetry[i], "telemetry", [](const auto& x) { return x.uav_id(); });
      n += keep(truth[i], "truth", [](const auto& x) { return x.uav_id(); });
    }
    if (n > 0) quiet_since = std::chrono::steady_clock::now();
  }
  for (const auto& [topic, samples] : got) std::cout << "got " << topic << " " << samples.size() << std::endl;
}

namespace {

// A lockstep mission of `steps` steps with `observers` declared, flown while the observer
// reader above is stopped for 250 ms of every 400: returns the observer's log, after
// checking that every process of the mission ended with 0.
std::string fly_with_observer(const std::string& name, int domain_id, int steps, int observers) {
  const auto dir = fresh_dir(name);
  const std::string m = mission_yaml(dir, domain_id, steps, fmt::format("  observers: {}\n", observers));
  ::setenv("UAVRELAY_OBSERVER_DOMAIN", std::to_string(domain_id).c_str(), 1);
  Process observer({fs::read_symlink("/proc/self/exe").string(), "[.observer-reader]"}, (dir / "observer.log").string());
  ::unsetenv("UAVRELAY_OBSERVER_DOMAIN");
  REQUIRE(eventually([&] { return observer.log().find("observer ready") != std::string::npos || !observer.running(); }, 60));
  Swarm s{m, dir, {}, {}};
  s.all_but_clock();
  Process& clock = s.clock();
  std::atomic<bool> flying{true};
  std::thread slow([&] {  // a reader that falls behind: stopped for 250 ms of every 400
    while (flying) {
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      observer.signal(SIGSTOP);
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      observer.signal(SIGCONT);
    }
  });
  const int clock_rc = clock.wait(240);
  flying = false;
  slow.join();
  observer.signal(SIGCONT);
  INFO("clock: " << clock.log());
  REQUIRE(clock_rc == 0);
  for (const char* p : {"recorder", "relay", "tracker1", "tracker2", "tracker3"}) {
    INFO(p << ": " << s.by_name[p]->log());
    REQUIRE(s.by_name[p]->wait(60) == 0);
  }
  REQUIRE(observer.wait(60) == 0);
  return observer.log() + "\n" + s.by_name["relay"]->log() + s.by_name["tracker1"]->log();
}

}  // namespace

TEST_CASE("observers: a declared reliable observer that keeps falling behind a lockstep mission receives every sample of every data topic",
          "[services][observers]") {
  const std::string log = fly_with_observer("observers-declared", domain::observers_declared, 300, 1);
  INFO(log);
  REQUIRE_THAT(log, Contains("got clock 300\n"));
  REQUIRE_THAT(log, Contains("got relay/state 300\n"));
  REQUIRE_THAT(log, Contains("got relay/plan 300\n"));
  REQUIRE_THAT(log, Contains("got relay/estimates 900\n"));
  REQUIRE_THAT(log, Contains("got telemetry 900\n"));
  REQUIRE_THAT(log, Contains("got truth 900\n"));
  REQUIRE_THAT(log, Contains("got step_done 1500\n"));  // the recorder, the relay and three trackers, 300 steps each
  REQUIRE_THAT(log, !Contains("not declared"));
}

TEST_CASE("observers: an undeclared one is not waited for, and every process whose topics it read says so, naming it",
          "[services][observers]") {
  const std::string log = fly_with_observer("observers-undeclared", domain::observers_undeclared, 300, 0);
  INFO(log);
  // One line per process and undeclared reader, naming every topic of the process it read.
  REQUIRE_THAT(log, Contains("rosbag2-like-observer read rt/mission/health, rt/relay/estimates, rt/relay/plan, rt/relay/state, "
                             "rt/sim/step_done outside the mission, not declared (mission.observers: 0)"));
  REQUIRE_THAT(log, Contains("rosbag2-like-observer read rt/mission/health, rt/sim/step_done, rt/tracker1/telemetry, "
                             "rt/tracker1/truth outside the mission, not declared (mission.observers: 0)"));
}
