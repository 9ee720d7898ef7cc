#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "uavrelay/network/disk_graph.hpp"
#include "uavrelay/radio/radio.hpp"

using namespace uavrelay::radio;

namespace {

// A radio of `kind` with range 1 km, the tests' common start.
RadioSettings km_radio(RadioKind kind) {
  RadioSettings s;
  s.kind = kind;
  s.range_m = 1000.0;
  return s;
}

std::vector<Vec2> random_points(std::mt19937_64& g, std::size_t n, double half_width_m) {
  std::uniform_real_distribution<double> u(-half_width_m, half_width_m);
  std::vector<Vec2> p(n);
  for (auto& x : p) x = Vec2(u(g), u(g));
  return p;
}

// Hop counts from node 0 by Floyd-Warshall on the disk graph (brute force).
std::vector<int> hops_brute_force(const std::vector<Vec2>& nodes, double range_m) {
  const std::size_t n = nodes.size();
  const int inf = 1 << 20;
  std::vector<int> d(n * n, inf);
  for (std::size_t i = 0; i < n; ++i) {
    d[i * n + i] = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (i != j && (nodes[i] - nodes[j]).norm() <= range_m) d[i * n + j] = 1;
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);
  std::vector<int> out(n);
  for (std::size_t j = 0; j < n; ++j) out[j] = d[j] >= inf ? -1 : d[j];
  return out;
}

double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

TEST_CASE("ideal radio delivers everything at once", "[radio]") {
  const Radio r({});
  const std::vector<Vec2> far{Vec2(1e7, 0), Vec2(-1e7, 3e6)};
  for (const auto& d : r.deliver(5, Vec2::Zero(), far)) {
    REQUIRE(d.delivered);
    REQUIRE(d.hops == 1);
    REQUIRE(d.delay_steps == 0);
  }
}

TEST_CASE("disk radio: delivered exactly when the disk graph joins tracker and relay, over the fewest hops",
          "[radio]") {
  std::mt19937_64 g(11);
  RadioSettings s = km_radio(RadioKind::kDisk);
  s.per_hop_delay_steps = 2;
  const Radio r(s);
  long delivered = 0, lost = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial % 12);
    const auto trackers = random_points(g, n, 2500.0);
    const Vec2 relay = random_points(g, 1, 2500.0).front();
    std::vector<Vec2> nodes{relay};
    nodes.insert(nodes.end(), trackers.begin(), trackers.end());
    const auto labels = uavrelay::network::disk_graph_components(nodes, s.range_m);
    const auto hops = hops_brute_force(nodes, s.range_m);
    const auto got = r.deliver(trial, relay, trackers);
    REQUIRE(got.size() == n);
    for (std::size_t i = 0; i < n; ++i) {
      INFO("trial " << trial << " tracker " << i);
      REQUIRE(got[i].delivered == (labels[i + 1] == labels[0]));
      REQUIRE(got[i].hops == std::max(hops[i + 1], 0));
      REQUIRE(got[i].delay_steps == 2 * got[i].hops);
      (got[i].delivered ? delivered : lost) += 1;
    }
  }
  // Both outcomes were exercised.
  REQUIRE(delivered > 1000);
  REQUIRE(lost > 1000);
}

TEST_CASE("several relays: each hears over the disk graph of trackers and live relays, forwarding included, and a dead relay does neither",
          "[radio][relays]") {
  std::mt19937_64 g(23);
  const Radio radio(km_radio(RadioKind::kDisk));
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial % 9), k = 2 + static_cast<std::size_t>(trial % 3);
    const auto trackers = random_points(g, n, 2500.0);
    const auto relay_points = random_points(g, k, 2500.0);
    std::vector<std::optional<Vec2>> relays(relay_points.begin(), relay_points.end());
    const std::size_t dead = static_cast<std::size_t>(trial) % (k + 1);  // k: none dead
    if (dead < k) relays[dead].reset();
    const auto got = radio.deliver_to_relays(trial, relays, trackers);
    REQUIRE(got.size() == k);
    for (std::size_t r = 0; r < k; ++r) {
      INFO("trial " << trial << ", relay " << r + 1 << (r == dead ? " (dead)" : ""));
      if (!relays[r]) {
        for (const auto& d : got[r]) REQUIRE_FALSE(d.delivered);
        continue;
      }
      // Brute force: relay r as node 0, then the trackers, then the other live relays.
      std::vector<Vec2> nodes{*relays[r]};
      nodes.insert(nodes.end(), trackers.begin(), trackers.end());
      for (std::size_t o = 0; o < k; ++o) {
        if (o != r && relays[o]) nodes.push_back(*relays[o]);
      }
      const auto hops = hops_brute_force(nodes, 1000.0);
      for (std::size_t i = 0; i < n; ++i) {
        REQUIRE(got[r][i].delivered == (hops[i + 1] > 0));
        REQUIRE(got[r][i].hops == std::max(hops[i + 1], 0));
      }
    }
  }
  // A chain: tracker - relay 2 - relay 1, 900 m links. Relay 1 hears over relay 2 (two
  // hops); with relay 2 dead, not at all.
  const std::vector<Vec2> one{Vec2(1800, 0)};
  std::vector<std::optional<Vec2>> chain{Vec2(0, 0), Vec2(900, 0)};
  REQUIRE(radio.deliver_to_relays(1, chain, one)[0][0].hops == 2);
  chain[1].reset();
  REQUIRE_FALSE(radio.deliver_to_relays(1, chain, one)[0][0].delivered);
}

TEST_CASE("several relays: relay 1 draws exactly as one relay when the others are out of reach, and the ideal radio and step 0 deliver to the live ones",
          "[radio][relays]") {
  std::mt19937_64 g(29);
  RadioSettings s = km_radio(RadioKind::kDisk);
  s.link_loss = 0.3;
  s.per_hop_delay_steps = 2;
  for (const RadioKind kind : {RadioKind::kDisk, RadioKind::kFading}) {
    s.kind = kind;
    const Radio radio(s);
    for (int step = 1; step < 100; ++step) {
      const auto trackers = random_points(g, 8, 1500.0);
      const Vec2 relay(0, 0);
      const std::vector<std::optional<Vec2>> with_far{relay, Vec2(1e6, 0), Vec2(0, 1e6)};
      const auto alone = radio.deliver(step, relay, trackers);
      const auto fleet = radio.deliver_to_relays(step, with_far, trackers);
      for (std::size_t i = 0; i < trackers.size(); ++i) {
        REQUIRE(fleet[0][i].delivered == alone[i].delivered);
        REQUIRE(fleet[0][i].hops == alone[i].hops);
        REQUIRE(fleet[0][i].delay_steps == alone[i].delay_steps);
        REQUIRE_FALSE(fleet[1][i].delivered);  // 1000 km away: no link at all
      }
    }
  }
  const std::vector<Vec2> trackers{Vec2(0, 0), Vec2(5e5, 0)};
  const std::vector<std::optional<Vec2>> relays{Vec2(0, 0), std::nullopt};
  for (const auto& d : {step_deliveries_to_relays(Radio(s), 0, relays, trackers),
                        step_deliveries_to_relays(Radio(km_radio(RadioKind::kIdeal)), 7, relays, trackers)}) {
    REQUIRE(d[0][0].delivered);
    REQUIRE(d[0][1].delivered);  // (500 km away: step 0 and the ideal radio deliver everything)
    REQUIRE(d[0][1].delay_steps == 0);
    REQUIRE_FALSE(d[1][0].delivered);  // the dead relay
  }
}

TEST_CASE("disk radio with loss: a link survives with 1 - loss, a two-hop path with (1 - loss)^2 (Monte Carlo)",
          "[radio]") {
  RadioSettings s = km_radio(RadioKind::kDisk);
  s.link_loss = 0.3;
  const Radio r(s);
  // Relay at 0, tracker 1 at 900 m, tracker 2 at 1800 m: only the chain 0-1-2.
  const std::vector<Vec2> trackers{Vec2(900, 0), Vec2(1800, 0)};
  const int steps = 40000;
  int one = 0, two = 0;
  for (int k = 0; k < steps; ++k) {
    const auto d = r.deliver(k, Vec2::Zero(), trackers);
    one += d[0].delivered ? 1 : 0;
    two += d[1].delivered ? 1 : 0;
    if (d[1].delivered) REQUIRE(d[1].hops == 2);
  }
  // Within 5 binomial standard deviations.
  const auto within = [&](int count, double p) {
    const double sd = std::sqrt(steps * p * (1 - p));
    return std::abs(count - steps * p) < 5 * sd;
  };
  REQUIRE(within(one, 0.7));
  REQUIRE(within(two, 0.49));
}

TEST_CASE("fading radio: PDR is 1/2 at R, follows Phi(-10 n log10(d/R) / sigma), and Monte Carlo agrees",
          "[radio]") {
  RadioSettings s = km_radio(RadioKind::kFading);
  REQUIRE(link_delivery_probability(s, 1000.0) == Approx(0.5).margin(1e-15));
  double previous = 1.0;
  for (double d = 10.0; d < 20000.0; d *= 1.1) {
    const double p = link_delivery_probability(s, d);
    REQUIRE(p <= previous);  // never better farther away
    REQUIRE(p == Approx(phi(-10.0 * 2.52 * std::log10(d / 1000.0) / 4.0)).margin(1e-15));
    previous = p;
  }
  REQUIRE(link_delivery_probability(s, 10.0) == 1.0);     // 8.3 sigma inside: certain
  REQUIRE(link_delivery_probability(s, 1.0e6) == 0.0);    // far outside: never
  const Radio r(s);
  for (const double d : {500.0, 1000.0, 1500.0}) {
    const std::vector<Vec2> one{Vec2(d, 0)};
    const int steps = 40000;
    int got = 0;
    for (int k = 0; k < steps; ++k) got += r.deliver(k, Vec2::Zero(), one)[0].delivered ? 1 : 0;
    const double p = link_delivery_probability(s, d);
    INFO("d = " << d << " m, PDR " << p);
    REQUIRE(std::abs(got - steps * p) < 5 * std::sqrt(steps * p * (1 - p)) + 1);
  }
}

TEST_CASE("fading radio: the table deliver() draws with is within 2e-6 of the exact PDR everywhere", "[radio]") {
  for (const auto& [n, sigma] : std::vector<std::pair<double, double>>{{2.52, 4.0}, {2.0, 8.0}, {4.0, 1.0}, {0.5, 20.0}}) {
    RadioSettings s = km_radio(RadioKind::kFading);
    s.path_loss_exponent = n;
    s.shadowing_sigma_db = sigma;
    const Radio r(s);
    double worst = 0.0;
    for (double ratio = 1e-4; ratio < 1e4; ratio *= 1.0007) {
      const double d = 1000.0 * ratio;
      worst = std::max(worst, std::abs(r.link_probability(d) - link_delivery_probability(s, d)));
    }
    INFO("n = " << n << ", sigma = " << sigma << " dB: worst " << worst);
    REQUIRE(worst < 2e-6);
    REQUIRE(r.link_probability(0.0) == 1.0);
    REQUIRE(r.link_probability(1000.0) == Approx(0.5).margin(1e-12));  // a table point: exact
    REQUIRE(r.link_probability(1e300) == 0.0);
  }
  // Disk is not tabulated: the exact probability, to the bit.
  const Radio disk(km_radio(RadioKind::kDisk));
  for (double d = 0.0; d < 3000.0; d += 0.25) REQUIRE(disk.link_probability(d) == link_delivery_probability(disk.settings(), d));
}

TEST_CASE("radio draws are deterministic per (seed, step) and independent of the order steps are asked in",
          "[radio]") {
  RadioSettings s = km_radio(RadioKind::kFading);
  s.seed = 42;
  const Radio a(s), b(s);
  std::mt19937_64 g(3);
  const auto trackers = random_points(g, 8, 1500.0);
  std::vector<std::vector<bool>> forward, backward(50);
  for (int k = 0; k < 50; ++k) {
    std::vector<bool> v;
    for (const auto& d : a.deliver(k, Vec2::Zero(), trackers)) v.push_back(d.delivered);
    forward.push_back(v);
  }
  for (int k = 49; k >= 0; --k) {
    for (const auto& d : b.deliver(k, Vec2::Zero(), trackers)) backward[static_cast<std::size_t>(k)].push_back(d.delivered);
  }
  REQUIRE(forward == backward);
  s.seed = 43;
  const Radio c(s);
  int differ = 0;
  for (int k = 0; k < 50; ++k) {
    std::vector<bool> v;
    for (const auto& d : c.deliver(k, Vec2::Zero(), trackers)) v.push_back(d.delivered);
    differ += v != forward[static_cast<std::size_t>(k)] ? 1 : 0;
  }
  REQUIRE(differ > 0);
}

TEST_CASE("radio settings are validated", "[radio]") {
  const auto bad = [](auto edit) {
    RadioSettings s;
    edit(s);
    return s;
  };
  REQUIRE_THROWS_AS(Radio(bad([](RadioSettings& s) { s.range_m = 0; })), std::invalid_argument);
  REQUIRE_THROWS_AS(Radio(bad([](RadioSettings& s) { s.range_m = NAN; })), std::invalid_argument);
  REQUIRE_THROWS_AS(Radio(bad([](RadioSettings& s) { s.link_loss = 1.0; })), std::invalid_argument);
  REQUIRE_THROWS_AS(Radio(bad([](RadioSettings& s) { s.per_hop_delay_steps = -1; })), std::invalid_argument);
  REQUIRE_THROWS_AS(Radio(bad([](RadioSettings& s) { s.shadowing_sigma_db = 0; })), std::invalid_argument);
  REQUIRE(parse_radio_kind("disk") == RadioKind::kDisk);
  REQUIRE_FALSE(parse_radio_kind("wifi").has_value());
}
