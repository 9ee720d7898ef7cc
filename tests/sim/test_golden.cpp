// Golden traces: the first 300 steps of two committed runs (tests/golden/v<schema>/,
// written by scripts/regenerate-golden with uavrelay-experiment) recomputed with the
// library and compared column by column, by name. Published numbers cannot drift
// unnoticed: a change to the models, the planner, the noise or the trace format fails
// here until the traces are regenerated on purpose (docs/formats.md, "Golden traces").
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "temp_file.hpp"
#include "uavrelay/config/scenario_config.hpp"
#include "uavrelay/sim/report.hpp"
#include "uavrelay/sim/run.hpp"

using namespace uavrelay;
namespace fs = std::filesystem;

namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

Table parse(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  t.header = test::split_csv(line);
  while (std::getline(in, line)) t.rows.push_back(test::split_csv(line));
  return t;
}

// What uavrelay-experiment writes for one run of configs/experiments/paper.yaml cut
// to `steps` steps (the same calls as tools/experiment, online preset or, with
// `paper_preset`, the paper preset: the authors' noise averaged over the file's
// paper_estimate_runs filter runs, then their greedy search).
std::string engine_trace(const std::string& scenario, double range_km, sim::Algorithm algorithm, int horizon, int steps,
                         bool paper_preset = false) {
  const auto x = config::load_experiment(std::string(UAVRELAY_SOURCE_DIR) + "/configs/experiments/paper.yaml");
  REQUIRE(x.preset == config::Preset::kOnline);
  auto trajs = config::build_trajectories(x.scenario);
  std::size_t ordinal = 0;
  while (ordinal < trajs.size() && trajs[ordinal].name != scenario) ++ordinal;
  REQUIRE(ordinal < trajs.size());
  auto& truth = trajs[ordinal];
  truth.states.resize(static_cast<std::size_t>(steps));
  std::ostringstream out;
  if (paper_preset) {
    sim::SensorSettings sensors = x.scenario.sensors;
    sensors.noise = sim::kAuthorsSensorNoise;
    estimation::KalmanModel filter = x.scenario.filter;
    filter.noise = sim::kAuthorsFilterNoise;
    const auto averaged = sim::averaged_estimates(truth, sensors, filter, x.paper_estimate_runs, sim::scenario_seed(x.seed, ordinal));
    const auto relay = config::relay_settings(x.scenario, algorithm, horizon, range_km * 1000.0, truth.step_s);
    sim::write_trace(out, sim::run_paper(truth, averaged, relay), truth.trackers());
    return out.str();
  }
  const auto settings = config::run_settings(x.scenario, algorithm, horizon, range_km * 1000.0, truth.step_s, x.seed, ordinal);
  sim::write_trace(out, sim::run_online(truth, settings), truth.trackers());
  return out.str();
}

bool numeric(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

}  // namespace

TEST_CASE("golden traces: the engine reproduces the committed runs column by column", "[sim][golden]") {
  std::string version = "v";
  version += std::to_string(sim::kTraceSchemaVersion);
  const fs::path dir = fs::path(UAVRELAY_SOURCE_DIR) / "tests" / "golden" / version;
  INFO("trace schema v" << sim::kTraceSchemaVersion << ": " << dir.string()
                        << " must exist; after a deliberate change run scripts/regenerate-golden (docs/formats.md)");
  REQUIRE(fs::is_directory(dir));
  struct Golden {
    const char* file;
    const char* scenario;
    double range_km;
    sim::Algorithm algorithm;
    int horizon;
    bool paper_preset;
  };
  for (const Golden g : {Golden{"1_100_hybrid_F4_300steps.csv", "1", 100.0, sim::Algorithm::kHybrid, 4, false},
                         Golden{"6_100_bridge_F2_300steps.csv", "6", 100.0, sim::Algorithm::kBridge, 2, false},
                         Golden{"paper_1_100_hybrid_F4_300steps.csv", "1", 100.0, sim::Algorithm::kHybrid, 4, true}}) {
    INFO(g.file);
    const Table want = parse(test::slurp(dir / g.file));
    const Table got = parse(engine_trace(g.scenario, g.range_km, g.algorithm, g.horizon, 300, g.paper_preset));
    // The schema: the same columns, by name, in the same order (a new column is a new
    // schema version and a regeneration).
    REQUIRE(got.header == want.header);
    REQUIRE(want.rows.size() == 300);
    REQUIRE(got.rows.size() == want.rows.size());
    long compared = 0;
    for (std::size_t c = 0; c < want.header.size(); ++c) {
      const std::string& name = want.header[c];
      for (std::size_t k = 0; k < want.rows.size(); ++k) {
        INFO("column " << name << ", step " << k);
        const std::string& w = want.rows[k].at(c);
        const std::string& a = got.rows[k].at(c);
        double wv = 0.0, av = 0.0;
        if (numeric(w, wv) && numeric(a, av) && std::isfinite(wv)) {
          // Printed with 17 significant digits: equal on this toolchain; 1e-9 relative
          // leaves room for another compiler's floating-point contraction.
          REQUIRE(av == Approx(wv).epsilon(1e-9).margin(1e-9));
        } else {
          REQUIRE(a == w);  // flags, "none", missing lists, nan
        }
        ++compared;
      }
    }
    REQUIRE(compared == static_cast<long>(want.header.size() * want.rows.size()));
  }
}
