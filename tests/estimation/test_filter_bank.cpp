#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "uavrelay/estimation/filter_bank.hpp"

using namespace uavrelay::estimation;

namespace {
TelemetrySample sample(UavId id, double t, double x) {
  TelemetrySample s;
  s.id = id;
  s.stamp_s = t;
  s.position_m = Vec3(x, 0, 0);
  s.velocity_mps = Vec3(10, 0, 0);
  return s;
}
}  // namespace

TEST_CASE("bank initializes per id and fuses in order", "[estimation][bank]") {
  FilterBank bank(FilterBankSettings{});
  REQUIRE(bank.ingest(sample(1, 0.0, 0.0)) == SampleVerdict::kInitialized);
  REQUIRE(bank.ingest(sample(2, 0.0, 100.0)) == SampleVerdict::kInitialized);
  REQUIRE(bank.ingest(sample(1, 2.0, 20.0)) == SampleVerdict::kFused);
  REQUIRE(bank.ids() == std::set<UavId>{1, 2});
  REQUIRE(bank.filter(1)->estimate().position_m().x() == Approx(20.0).margin(1.0));
  REQUIRE(bank.filter(3) == nullptr);
  REQUIRE(bank.counters().accepted_count() == 3);
  REQUIRE(bank.counters().rejected() == 0);
}

TEST_CASE("bad samples are rejected, counted and never touch a filter", "[estimation][bank]") {
  FilterBankSettings settings;
  settings.roster = std::set<UavId>{1, 2};
  FilterBank bank(settings);
  REQUIRE(bank.ingest(sample(1, 0.0, 0.0)) == SampleVerdict::kInitialized);
  REQUIRE(bank.ingest(sample(1, 2.0, 20.0)) == SampleVerdict::kFused);
  const Estimate before = bank.filter(1)->estimate();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  TelemetrySample s = sample(1, 4.0, 40.0);
  s.position_m.y() = nan;
  REQUIRE(bank.ingest(s) == SampleVerdict::kRejectedNonFinite);
  s = sample(1, 4.0, 40.0);
  s.accel_mps2.z() = inf;
  REQUIRE(bank.ingest(s) == SampleVerdict::kRejectedNonFinite);
  REQUIRE(bank.ingest(sample(1, nan, 40.0)) == SampleVerdict::kRejectedNonFinite);
  s = sample(1, 4.0, 40.0);
  s.velocity_mps.x() = 5000.0;
  REQUIRE(bank.ingest(s) == SampleVerdict::kRejectedImplausible);
  REQUIRE(bank.ingest(sample(1, 4.0, 1.0e9)) == SampleVerdict::kRejectedImplausible);
  REQUIRE(bank.ingest(sample(1, 2.0, 20.0)) == SampleVerdict::kRejectedDuplicate);
  REQUIRE(bank.ingest(sample(1, 1.0, 10.0)) == SampleVerdict::kRejectedOutOfOrder);
  REQUIRE(bank.ingest(sample(9, 1.0, 10.0)) == SampleVerdict::kRejectedUnknownId);

  const Estimate after = bank.filter(1)->estimate();
  REQUIRE(after.x == before.x);
  REQUIRE(after.P == before.P);
  REQUIRE(*bank.last_stamp_s(1) == 2.0);
  REQUIRE(bank.filter(9) == nullptr);

  const SampleCounters& c = bank.counters();
  REQUIRE(c.count(SampleVerdict::kRejectedNonFinite) == 3);
  REQUIRE(c.count(SampleVerdict::kRejectedImplausible) == 2);
  REQUIRE(c.count(SampleVerdict::kRejectedDuplicate) == 1);
  REQUIRE(c.count(SampleVerdict::kRejectedOutOfOrder) == 1);
  REQUIRE(c.count(SampleVerdict::kRejectedUnknownId) == 1);
  REQUIRE(c.rejected() == 8);
  REQUIRE(bank.counters(1).rejected() == 7);
  REQUIRE(bank.counters(9).rejected() == 1);
  // A good sample afterwards is fused normally.
  REQUIRE(bank.ingest(sample(1, 4.0, 40.0)) == SampleVerdict::kFused);
  REQUIRE(to_string(SampleVerdict::kRejectedOutOfOrder) == "rejected_out_of_order");
}

TEST_CASE("estimate_at predicts forward from the last fused sample", "[estimation][bank]") {
  FilterBank bank(FilterBankSettings{});
  (void)bank.ingest(sample(1, 0.0, 0.0));
  const auto e = bank.estimate_at(1, 8.0);
  REQUIRE(e.has_value());
  REQUIRE(e->position_m().x() == Approx(80.0));
  REQUIRE(e->P.trace() > bank.filter(1)->estimate().P.trace());
  REQUIRE_FALSE(bank.estimate_at(2, 8.0).has_value());
}

TEST_CASE("innovation gate: a 5000 km jump is refused, a true jump recovers after three, genuine noise never gated",
          "[estimation][filter_bank][gate]") {
  FilterBank bank(FilterBankSettings{});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const NoiseSettings noise;
  // A target at 20 m/s east, measured with the model's own noise (Monte Carlo, 20 000 samples).
  const auto measured = [&](double t) {
    TelemetrySample s;
    s.id = 1;
    s.stamp_s = t;
    s.position_m = Vec3(20.0 * t + noise.position_sigma_m * n(rng), noise.position_sigma_m * n(rng), noise.position_sigma_m * n(rng));
    s.velocity_mps = Vec3(20.0 + noise.velocity_sigma_mps * n(rng), noise.velocity_sigma_mps * n(rng), noise.velocity_sigma_mps * n(rng));
    s.accel_mps2 = Vec3::Zero();
    return s;
  };
  for (int k = 0; k < 20000; ++k) REQUIRE(accepted(bank.ingest(measured(2.0 * k))));
  REQUIRE(bank.counters(1).count(SampleVerdict::kRejectedInnovation) == 0);
  // A forged jump of 5000 km: refused, the estimate stays where it was.
  double t = 40000.0;
  auto forged = measured(t);
  forged.position_m.x() += 5.0e6;
  REQUIRE(bank.ingest(forged) == SampleVerdict::kRejectedInnovation);
  REQUIRE(std::abs(bank.estimate_at(1, t)->position_m().x() - 20.0 * t) < 50.0);
  REQUIRE(accepted(bank.ingest(measured(t))));  // the next genuine sample is fused
  // The tracker truly jumps by 50 km (a re-surveyed origin): three refusals, then a restart.
  for (int i = 1; i <= 3; ++i) {
    auto s = measured(t + 2.0 * i);
    s.position_m.y() += 5.0e4;
    REQUIRE(bank.ingest(s) == SampleVerdict::kRejectedInnovation);
  }
  auto s = measured(t + 8.0);
  s.position_m.y() += 5.0e4;
  REQUIRE(bank.ingest(s) == SampleVerdict::kReinitialized);
  auto s2 = measured(t + 10.0);
  s2.position_m.y() += 5.0e4;
  REQUIRE(bank.ingest(s2) == SampleVerdict::kFused);
  REQUIRE(std::abs(bank.estimate_at(1, t + 10.0)->position_m().y() - 5.0e4) < 50.0);
}

TEST_CASE("stamps beyond the plausible span are refused, a gap beyond max_gap_s restarts the filter, "
          "and no sequence of plausible samples makes an estimate non-finite",
          "[estimation][bank]") {
  FilterBankSettings settings;
  FilterBank bank(settings);
  // The case the telemetry fuzzer found: a first sample stamped -1.8e236 s, then one at
  // 0 s; predicting across 1.8e236 s overflowed the covariance to inf and NaN.
  REQUIRE(bank.ingest(sample(1, -1.826153306480648e+236, 0.0)) == SampleVerdict::kRejectedImplausible);
  REQUIRE(bank.ingest(sample(1, settings.max_abs_stamp_s * 1.5, 0.0)) == SampleVerdict::kRejectedImplausible);
  REQUIRE(bank.filter(1) == nullptr);
  // At the edge of the span: accepted; the next, a span later, restarts from itself.
  REQUIRE(bank.ingest(sample(1, -settings.max_abs_stamp_s, 5.0)) == SampleVerdict::kInitialized);
  REQUIRE(bank.ingest(sample(1, settings.max_abs_stamp_s, 7.0)) == SampleVerdict::kReinitialized);
  REQUIRE(bank.filter(1)->estimate().x.allFinite());
  REQUIRE(bank.filter(1)->estimate().position_m().x() == 7.0);
  REQUIRE(bank.filter(1)->estimate().P == bank.filter(1)->model().measurement_covariance());
  // Just within the gap: predicted and fused as usual; just beyond it: restarted.
  FilterBank b2(settings);
  REQUIRE(b2.ingest(sample(2, 0.0, 0.0)) == SampleVerdict::kInitialized);
  REQUIRE(b2.ingest(sample(2, settings.max_gap_s, 10.0 * settings.max_gap_s)) == SampleVerdict::kFused);
  REQUIRE(b2.ingest(sample(2, 2.0 * settings.max_gap_s + 1.0, 0.0)) == SampleVerdict::kReinitialized);
  REQUIRE(b2.counters().count(SampleVerdict::kReinitialized) == 1);
  // Extreme but plausible samples, in every order of magnitude of the gap: always finite.
  FilterBank b3(settings);
  double t = -settings.max_abs_stamp_s;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    t += std::pow(10.0, 6.0 * (u(rng) + 1.0) / 2.0 - 3.0);  // gaps of 1 ms .. 1000 s
    TelemetrySample s;
    s.id = 3;
    s.stamp_s = t;
    s.position_m = settings.max_abs_position_m * Vec3(u(rng), u(rng), u(rng));
    s.velocity_mps = settings.max_speed_mps / 2.0 * Vec3(u(rng), u(rng), u(rng));
    s.accel_mps2 = settings.max_accel_mps2 / 2.0 * Vec3(u(rng), u(rng), u(rng));
    (void)b3.ingest(s);
    REQUIRE(b3.filter(3)->estimate().x.allFinite());
    REQUIRE(b3.filter(3)->estimate().P.allFinite());
  }
}

TEST_CASE("a stale track is reacquired: after an outage in which the tracker turned, its first genuine sample restarts the filter",
          "[estimation][filter_bank][gate]") {
  // A tracker at 35 m/s heading 45 degrees, sampled every 2 s to t = 100 s, then silent
  // for `gap` seconds in which it turned 15 degrees (as the published trackers do every
  // 128 s): the prediction across the gap misses the turn by ~9 m/s.
  const double v = 35.0, h0 = M_PI / 4, h1 = h0 + M_PI / 12;
  const auto heading = [&](double h) { return Vec3(v * std::cos(h), v * std::sin(h), 0.0); };
  const auto fly = [&](FilterBank& bank, double gap) {
    for (double t = 0.0; t <= 100.0; t += 2.0) REQUIRE(accepted(bank.ingest({1, t, heading(h0) * t, heading(h0), Vec3::Zero()})));
    const Vec3 turned_at = heading(h0) * 100.0;
    std::vector<SampleVerdict> out;
    for (int k = 0; k < 5; ++k) {
      const double t = 100.0 + gap + 2.0 * k;
      out.push_back(bank.ingest({1, t, turned_at + heading(h1) * (t - 100.0), heading(h1), Vec3::Zero()}));
    }
    return out;
  };
  using V = SampleVerdict;
  {  // 20 s unseen (more than stale_after_s = 10): the first sample back restarts it
    FilterBank bank(FilterBankSettings{});
    REQUIRE(fly(bank, 20.0) == std::vector<V>{V::kReacquired, V::kFused, V::kFused, V::kFused, V::kFused});
    REQUIRE(bank.counters(1).count(V::kRejectedInnovation) == 0);
    REQUIRE((bank.filter(1)->estimate().velocity_mps() - heading(h1)).norm() < 0.5);  // the new heading
  }
  {  // 4 s (not stale): the gate applies: refused at 104, 106, 108 s; at 110 s (10 s
     // since the last fused sample, not more) the third refusal's restart comes first
    FilterBank bank(FilterBankSettings{});
    REQUIRE(fly(bank, 4.0) == std::vector<V>{V::kRejectedInnovation, V::kRejectedInnovation, V::kRejectedInnovation, V::kReinitialized, V::kFused});
  }
  {  // 8 s: refused at 108 and 110 s, then 12 s since the last fused one: stale, reacquired
    FilterBank bank(FilterBankSettings{});
    REQUIRE(fly(bank, 8.0) == std::vector<V>{V::kRejectedInnovation, V::kRejectedInnovation, V::kReacquired, V::kFused, V::kFused});
  }
  {  // stale_after_s = 0: no track is ever stale, three refusals then the restart as before
    FilterBankSettings s;
    s.stale_after_s = 0.0;
    FilterBank bank(s);
    REQUIRE(fly(bank, 20.0) == std::vector<V>{V::kRejectedInnovation, V::kRejectedInnovation, V::kRejectedInnovation, V::kReinitialized, V::kFused});
  }
  {  // a forged jump on a fresh track is still refused, and counted as such
    FilterBank bank(FilterBankSettings{});
    for (double t = 0.0; t <= 100.0; t += 2.0) REQUIRE(accepted(bank.ingest({1, t, heading(h0) * t, heading(h0), Vec3::Zero()})));
    REQUIRE(bank.ingest({1, 102.0, heading(h0) * 102.0 + Vec3(3000.0, 0.0, 0.0), heading(h0), Vec3::Zero()}) == V::kRejectedInnovation);
    REQUIRE(to_string(V::kReacquired) == "reacquired");
    REQUIRE(accepted(V::kReacquired));
  }
}
