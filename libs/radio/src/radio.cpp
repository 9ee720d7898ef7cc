#include "uavrelay/radio/radio.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "uavrelay/core/rng.hpp"

namespace uavrelay::radio {
namespace {

// Beyond this many sigmas Phi is 0 or 1 to within 1e-16 (Phi(-8.3) ~ 5e-17).
constexpr double kCertainSigmas = 8.3;

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

std::string_view to_string(RadioKind kind) {
  switch (kind) {
    case RadioKind::kIdeal: return "ideal";
    case RadioKind::kDisk: return "disk";
    case RadioKind::kFading: return "fading";
  }
  return "?";
}

std::optional<RadioKind> parse_radio_kind(std::string_view name) {
  for (const RadioKind k : {RadioKind::kIdeal, RadioKind::kDisk, RadioKind::kFading}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

double link_delivery_probability(const RadioSettings& s, double distance_m) {
  switch (s.kind) {
    case RadioKind::kIdeal: return 1.0;
    case RadioKind::kDisk: return distance_m <= s.range_m ? 1.0 - s.link_loss : 0.0;
    case RadioKind::kFading: {
      if (distance_m <= 0.0) return 1.0;
      // z = margin mean / sigma; PDR = Phi(z) = erfc(-z / sqrt 2) / 2.
      const double z = -10.0 * s.path_loss_exponent * std::log10(distance_m / s.range_m) / s.shadowing_sigma_db;
      if (z >= kCertainSigmas) return 1.0;
      if (z <= -kCertainSigmas) return 0.0;
      return 0.5 * std::erfc(-z / std::sqrt(2.0));
    }
  }
  return 0.0;
}

Radio::Radio(RadioSettings settings) : settings_(settings) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("radio: " + what); };
  if (!finite_positive(settings_.range_m)) bad("range_m must be > 0 and finite");
  if (!(settings_.link_loss >= 0.0 && settings_.link_loss < 1.0)) bad("link_loss must be in [0, 1)");
  if (settings_.per_hop_delay_steps < 0) bad("per_hop_delay_steps must be >= 0");
  if (!finite_positive(settings_.path_loss_exponent)) bad("path_loss_exponent must be > 0 and finite");
  if (!finite_positive(settings_.shadowing_sigma_db)) bad("shadowing_sigma_db must be > 0 and finite");
  if (settings_.kind == RadioKind::kFading) fading_ = PdrTable(settings_);
}

Radio::PdrTable::PdrTable(const RadioSettings& s) {
  // z = -10 n log10(d / R) / sigma = -5 n log10(rho) / sigma is beyond +-8.3 (PDR 1 or
  // 0) outside rho = 10^(-+8.3 sigma / 5 n): tabulate the octaves in between.
  const double log10_edge = kCertainSigmas * s.shadowing_sigma_db / (5.0 * s.path_loss_exponent);
  // At most the normal doubles' octaves (a very wide region is a shallow one: few
  // points per octave).
  const double octaves = std::min(log10_edge * std::log2(10.0), 1021.0);
  first_octave_ = static_cast<int>(std::floor(-octaves)) - 1;
  end_octave_ = static_cast<int>(std::ceil(octaves)) + 1;
  // PDR = Phi(-a t) with t = ln rho, a = 5 n / (sigma ln 10). Linear in rho over a
  // relative step h of rho errs by at most about h^2 / 8 * (0.242 a^2 + 0.4 a) (the
  // curvature of Phi in t, and of t = ln rho): h from that for an error of 1e-6.
  const double a = 5.0 * s.path_loss_exponent / (s.shadowing_sigma_db * std::log(10.0));
  const double h = std::sqrt(8e-6 / (0.242 * a * a + 0.4 * a));
  sub_bits_ = static_cast<unsigned>(std::clamp(std::ceil(-std::log2(h)), 1.0, 16.0));
  const int per_octave = 1 << sub_bits_;
  p_.reserve(static_cast<std::size_t>((end_octave_ - first_octave_) * per_octave + 1));
  for (int e = first_octave_; e < end_octave_; ++e) {
    for (int sub = 0; sub < per_octave; ++sub) {
      const double rho = std::ldexp(1.0 + static_cast<double>(sub) / per_octave, e);
      p_.push_back(link_delivery_probability(s, s.range_m * std::sqrt(rho)));
    }
  }
  p_.push_back(link_delivery_probability(s, s.range_m * std::sqrt(std::ldexp(1.0, end_octave_))));
}

double Radio::PdrTable::operator()(double rho) const {
  if (!(rho > 0.0)) return 1.0;
  const auto bits = std::bit_cast<std::uint64_t>(rho);
  const int e = static_cast<int>((bits >> 52U) & 0x7ffU) - 1023;
  if (e < first_octave_) return p_.front();  // 1: well inside R (also subnormal rho)
  if (e >= end_octave_) return p_.back();    // 0: well outside (also inf)
  const unsigned low_bits = 52U - sub_bits_;
  const std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52U) - 1U);
  const std::size_t i = (static_cast<std::size_t>(e - first_octave_) << sub_bits_) +
                        static_cast<std::size_t>(mantissa >> low_bits);
  const double frac = static_cast<double>(mantissa & ((std::uint64_t{1} << low_bits) - 1U)) *
                      std::ldexp(1.0, -static_cast<int>(low_bits));
  return p_[i] + frac * (p_[i + 1] - p_[i]);
}

double Radio::squared_link_probability(double distance2_m2) const {
  if (settings_.kind == RadioKind::kFading) return fading_(distance2_m2 / (settings_.range_m * settings_.range_m));
  return link_delivery_probability(settings_, std::sqrt(distance2_m2));
}

double Radio::link_probability(double distance_m) const { return squared_link_probability(distance_m * distance_m); }

std::vector<Delivery> Radio::deliver(std::int64_t step, const Vec2& relay_m, std::span<const Vec2> trackers_m) const {
  const std::optional<Vec2> relay[1] = {relay_m};
  return std::move(deliver_to_relays(step, relay, trackers_m).front());
}

std::vector<std::vector<Delivery>> Radio::deliver_to_relays(std::int64_t step, std::span<const std::optional<Vec2>> relays_m,
                                                           std::span<const Vec2> trackers_m) const {
  const std::size_t trackers = trackers_m.size(), relays = relays_m.size();
  std::vector<std::vector<Delivery>> out(relays, std::vector<Delivery>(trackers, Delivery{false, 0, 0}));
  if (settings_.kind == RadioKind::kIdeal) {
    for (std::size_t r = 0; r < relays; ++r) {
      if (relays_m[r]) out[r].assign(trackers, Delivery{true, 1, settings_.per_hop_delay_steps});
    }
    return out;
  }
  // Nodes: relay 1 = 0, trackers 1..N, relays 2..K = N + 1 ...; a dead relay is a node
  // without links.
  const std::size_t n = trackers + std::max<std::size_t>(relays, 1);
  const auto node_of_relay = [&](std::size_t r) { return r == 0 ? std::size_t{0} : trackers + r; };
  std::vector<const Vec2*> at(n, nullptr);
  for (std::size_t i = 0; i < trackers; ++i) at[i + 1] = &trackers_m[i];
  for (std::size_t r = 0; r < relays; ++r) {
    if (relays_m[r]) at[node_of_relay(r)] = &*relays_m[r];
  }
  // This step's links. Each link's draw is a hash of (seed, step, i, j): independent of
  // every other link and of the geometry, costs nothing when the link is certain, and
  // needs no generator state (seeding a Mersenne Twister per step cost 2.5 us).
  const std::uint64_t step_key = derive_seed(settings_.seed, static_cast<std::uint64_t>(step));
  std::vector<std::uint8_t> link(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (at[i] == nullptr) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (at[j] == nullptr) continue;
      const double p = squared_link_probability((*at[i] - *at[j]).squaredNorm());
      std::uint8_t up = p >= 1.0 ? 1 : 0;
      if (p > 0.0 && p < 1.0) {
        const std::uint64_t h = derive_seed(step_key, (static_cast<std::uint64_t>(i) << 32U) | j);
        up = static_cast<double>(h >> 11U) * 0x1.0p-53 < p ? 1 : 0;
      }
      link[i * n + j] = up;
      link[j * n + i] = up;
    }
  }
  // Hops from each live relay (breadth-first): the shortest path of surviving links.
  std::vector<int> hops(n);
  std::vector<std::size_t> queue;
  queue.reserve(n);
  for (std::size_t r = 0; r < relays; ++r) {
    if (!relays_m[r]) continue;
    const std::size_t source = node_of_relay(r);
    std::fill(hops.begin(), hops.end(), -1);
    queue.assign(1, source);
    hops[source] = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t a = queue[head];
      for (std::size_t b = 0; b < n; ++b) {
        if (hops[b] < 0 && link[a * n + b] != 0) {
          hops[b] = hops[a] + 1;
          queue.push_back(b);
        }
      }
    }
    for (std::size_t i = 0; i < trackers; ++i) {
      const int h = hops[i + 1];
      out[r][i] = h > 0 ? Delivery{true, h, h * settings_.per_hop_delay_steps} : Delivery{false, 0, 0};
    }
  }
  return out;
}

std::vector<Delivery> step_deliveries(const Radio& radio, std::int64_t step, const Vec2& relay_before_m,
                                      std::span<const Vec2> trackers_m) {
  if (radio.settings().kind == RadioKind::kIdeal || step <= 0) return std::vector<Delivery>(trackers_m.size());
  return radio.deliver(step, relay_before_m, trackers_m);
}

std::vector<std::vector<Delivery>> step_deliveries_to_relays(const Radio& radio, std::int64_t step,
                                                             std::span<const std::optional<Vec2>> relays_before_m,
                                                             std::span<const Vec2> trackers_m) {
  if (radio.settings().kind == RadioKind::kIdeal || step <= 0) {
    std::vector<std::vector<Delivery>> out(relays_before_m.size(), std::vector<Delivery>(trackers_m.size()));
    for (std::size_t r = 0; r < relays_before_m.size(); ++r) {
      if (!relays_before_m[r]) out[r].assign(trackers_m.size(), Delivery{false, 0, 0});
    }
    return out;
  }
  return radio.deliver_to_relays(step, relays_before_m, trackers_m);
}

}  // namespace uavrelay::radio
