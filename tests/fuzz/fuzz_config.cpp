// libFuzzer target: the YAML loaders (scenario, experiment and mission files).
//
// Every input is given to all three parsers. Contract checked: a parser either returns
// a configuration inside config::limits or throws config::ConfigError; anything else
// (another exception, a crash, a leak, a hang) is a finding. Relative paths in the
// input resolve against configs/missions/, so seeds that name real scenario files and
// flight logs reach the code behind them.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "uavrelay/config/error.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/config/scenario_config.hpp"

namespace {

using namespace uavrelay::config;

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_config: contract broken: %s\n", what);
  std::abort();
}

void check(const ScenarioConfig& s) {
  if (s.steps < 1 || s.steps > limits::kMaxSteps) broken("scenario steps outside limits");
  if (!(s.step_s > 0.0) || !std::isfinite(s.step_s)) broken("step_s not positive and finite");
  for (double r : s.ranges_m) {
    if (!(r > 0.0) || r > limits::kMaxRangeKm * 1000.0) broken("a range outside limits");
  }
  if (s.random_scenarios < 1 || s.random_scenarios > limits::kMaxRandomScenarios) broken("random scenarios outside limits");
  if (s.trackers.size() > static_cast<std::size_t>(limits::kMaxTrackers)) broken("more trackers than the limit");
  (void)scenario_names(s);
}

template <class Parse>
void one(const Parse& parse) {
  try {
    parse();
  } catch (const ConfigError&) {
    // the documented refusal
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  const std::string file = std::string(UAVRELAY_SOURCE_DIR) + "/configs/missions/fuzz.yaml";
  one([&] { check(parse_scenario(yaml, file)); });
  one([&] {
    const ExperimentConfig x = parse_experiment(yaml, file);
    check(x.scenario);
    if (x.jobs < 1 || x.jobs > limits::kMaxJobs) broken("jobs outside limits");
    for (int h : x.horizons) {
      if (h < 1 || h > limits::kMaxHorizon) broken("a horizon outside limits");
    }
  });
  one([&] {
    const MissionConfig m = parse_mission(yaml, file);
    check(m.scenario);
    if (m.horizon < 1 || m.horizon > limits::kMaxHorizon) broken("mission horizon outside limits");
    if (!(m.range_m > 0.0) || m.range_m > limits::kMaxRangeKm * 1000.0) broken("mission range outside limits");
    if (m.domain_id < 0 || m.domain_id > 230) broken("domain id outside 0..230");
  });
  return 0;
}
