#pragma once
// What uavrelay-launch starts and what it says at the end, without processes: the
// children of a mission (names, command lines and kinds from the role table,
// mission/roles.hpp), in start order, and the closing report read from the recorder's
// summary and the relays' sample verdicts. The launcher runs the plan (its children.hpp)
// under mission::Supervisor; tests check the plan and the report directly.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uavrelay/sim/report.hpp"

namespace uavrelay::mission {

struct LaunchSettings {
  std::string bin_dir;       ///< where the sibling executables are
  std::string mission_file;
  std::string out_dir;
  int domain = 0;
  double time_scale = 0.0;   ///< > 0: every child runs in real time at this speed-up
  int observers = -1;        ///< >= 0: every child's --observers (overrides mission.observers)
  std::vector<std::string> discovery_servers;  ///< ADDR:PORT each, passed to every child
  std::vector<std::string> peers;              ///< ADDR[:PORT] each, passed to every child
  /// Start fast-discovery-server (id 0) on this address and port first.
  std::optional<std::pair<std::string, int>> own_discovery_server;
  bool record_mcap = false;  ///< the recorder also writes <out>/mission.mcap
  std::string mcap_compression = "zstd";  ///< its chunks' (none, zstd, lz4)
  int relays = 1;            ///< relay.count K: "relay", or relay1..relayK
  bool radio = false;        ///< a simulated radio (network.radio other than ideal)
  std::vector<std::uint32_t> tracker_ids;
};

struct LaunchChild {
  std::string name;               ///< its process name (mission/roles.hpp), or "discovery"
  std::vector<std::string> argv;  ///< its first command line (a restart runs it again)
  bool uav = false;               ///< a UAV process: restartable
  bool server = false;            ///< runs until stopped (the discovery server)
};

/// The children in start order: the discovery server (when the launch starts one), the
/// recorder, the relays, the radio, the trackers, the clock last.
[[nodiscard]] std::vector<LaunchChild> launch_plan(const LaunchSettings& s);

/// Testing (--child-args NAME=ARGS): ARGS, split on blanks, appended to the command line
/// of every child named NAME. Returns why a spec is malformed, or nothing.
[[nodiscard]] std::optional<std::string> inject_args(std::vector<LaunchChild>& children, const std::vector<std::string>& specs);

/// One relay's sample verdicts as the launcher read them (relay_samples.csv).
struct VerdictFile {
  std::string path;
  std::optional<long> rejected;  ///< nothing: the file is missing (that relay never finished)
};

/// The launcher's closing lines. `problem` lines go to stderr, the others to stdout.
struct ReportLine {
  std::string text;  ///< with its '\n'
  bool problem = false;
};

struct LaunchOutcome {
  std::optional<sim::SummaryRow> summary;  ///< the recorder's summary.csv (nothing: none written)
  double step_s = 1.0;
  int relays = 1;
  std::vector<VerdictFile> verdicts;       ///< one per relay
  std::vector<std::string> died;           ///< UAV processes that died during the mission
  int status = 0;                          ///< Supervisor::result()
  std::optional<std::string> figure;       ///< the trajectory PNG, when it was drawn
};

/// The connectivity summary, the rejected samples, who died, the figure, and the last
/// line: "mission status N: what" (a STOP keeps 0 and says where it stopped: partial).
[[nodiscard]] std::vector<ReportLine> launch_report(const LaunchOutcome& o);

/// A relay's rejected samples from its verdicts CSV's text (the `rejected` rows' last column).
[[nodiscard]] long rejected_samples(const std::string& verdicts_csv);

}  // namespace uavrelay::mission
