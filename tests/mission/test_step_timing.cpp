// The clock's step timing (mission::StepTiming) against brute force: random report
// times, the exact quantiles from the sorted per-step maxima, the histogram's within
// its 5 % bins.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "uavrelay/mission/step_timing.hpp"

using namespace uavrelay::mission;

namespace {
double exact_quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}
}  // namespace

TEST_CASE("step timing: per kind, the tick to the slowest report of that kind, quantiles within 5 % of brute force",
          "[mission][timing]") {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> tracker_s(std::log(1e-3), 0.5), relay_extra_s(std::log(3e-3), 0.3);
  const int window = 3, steps = 4000, trackers = 8;
  StepTiming timing(window);
  std::map<std::string, std::vector<double>> slowest;  // per kind, per step
  std::vector<double> intervals;
  double t = 1000.0;
  for (int k = 0; k < steps; ++k) {
    timing.ticked(k, t);
    double worst_tracker = 0.0;
    for (int i = 1; i <= trackers; ++i) {
      const double d = tracker_s(rng);
      worst_tracker = std::max(worst_tracker, d);
      timing.reported("tracker" + std::to_string(i), k, t + d);
    }
    const double relay = worst_tracker + relay_extra_s(rng);
    timing.reported("relay", k, t + relay);
    timing.reported("recorder", k, t + relay + 0.5e-3);
    timing.reported("tracker1", k - 100, t);  // a stray report of a step long counted: ignored
    slowest["trackers"].push_back(worst_tracker);
    slowest["relays"].push_back(relay);
    slowest["recorder"].push_back(relay + 0.5e-3);
    const double next = t + relay + 1e-3;
    intervals.push_back(next - t);
    t = next;
  }
  intervals.pop_back();  // the interval after the last tick never happens
  timing.finish();
  const auto summary = timing.summary();
  REQUIRE(summary.size() == 4);
  for (const auto& st : summary) {
    const auto& exact = st.kind == "tick interval" ? intervals : slowest.at(st.kind);
    INFO(st.kind);
    REQUIRE(st.steps == exact.size());
    CHECK(st.median_ms == Approx(1e3 * exact_quantile(exact, 0.5)).epsilon(0.05));
    CHECK(st.p90_ms == Approx(1e3 * exact_quantile(exact, 0.9)).epsilon(0.05));
    CHECK(st.p99_ms == Approx(1e3 * exact_quantile(exact, 0.99)).epsilon(0.05));
    double sum = 0.0;
    for (double x : exact) sum += x;
    CHECK(st.mean_ms == Approx(1e3 * sum / static_cast<double>(exact.size())).epsilon(1e-9));
  }
  CHECK(summary[0].kind == "trackers");
  CHECK(summary[1].kind == "relays");
  CHECK(summary[2].kind == "recorder");
}

TEST_CASE("step timing: the kinds of participants, an empty histogram, negative durations not counted", "[mission][timing]") {
  CHECK(participant_kind("tracker12") == "trackers");
  CHECK(participant_kind("relay2") == "relays");
  CHECK(participant_kind("relay") == "relays");
  CHECK(participant_kind("recorder") == "recorder");
  DurationHistogram h;
  CHECK(h.quantile(0.5) == 0.0);
  h.add(-1.0);
  h.add(std::nan(""));
  CHECK(h.count() == 0);
  h.add(0.25);
  CHECK(h.quantile(0.5) == Approx(0.25).epsilon(0.05));
}
