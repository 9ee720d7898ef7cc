// libFuzzer target: the flight-log parser (CSV), mobility::parse_flight_log.
//
// Contract checked: the parser either returns a trajectory inside the limits it was
// given, every state finite, or throws mobility::FlightLogError naming the log; anything
// else is a finding. The limits are the configuration's speed and tracker limits with a
// small grid (the fuzzer should explore the parser, not allocate the 1.5 GB that
// config::limits allows; that bound has its own unit test).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/mobility/flight_log.hpp"

namespace {
[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_flight_log: contract broken: %s\n", what);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavrelay;
  mobility::FlightLogLimits lim;
  lim.max_speed_mps = config::limits::kMaxSpeedMps;
  lim.max_trackers = static_cast<std::size_t>(config::limits::kMaxTrackers);
  lim.max_steps = 4096;
  lim.max_samples = 4096;
  lim.max_states = 16384;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const mobility::Trajectory t = mobility::parse_flight_log(text, "fuzz.csv", 2.0, lim);
    if (t.ids.empty() || t.ids.size() > lim.max_trackers) broken("tracker count outside limits");
    if (t.steps() < 1 || t.steps() > lim.max_steps) broken("grid steps outside limits");
    if (t.steps() * t.ids.size() > lim.max_states) broken("tracker states outside limits");
    for (const auto& row : t.states) {
      if (row.size() != t.ids.size()) broken("a grid row without every tracker");
      for (const auto& s : row) {
        if (!s.position_m.allFinite() || !s.velocity_mps.allFinite() || !s.accel_mps2.allFinite()) {
          broken("a non-finite state");
        }
      }
    }
  } catch (const mobility::FlightLogError& e) {
    if (std::string_view(e.what()).substr(0, 8) != "fuzz.csv") broken("an error that does not name the log");
  }
  return 0;
}
