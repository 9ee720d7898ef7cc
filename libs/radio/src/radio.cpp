#include "uavrelay/radio/radio.hpp"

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
}

std::vector<Delivery> Radio::deliver(std::int64_t step, const Vec2& relay_m, std::span<const Vec2> trackers_m) const {
  const std::size_t trackers = trackers_m.size();
  std::vector<Delivery> out(trackers);
  if (settings_.kind == RadioKind::kIdeal) {
    for (auto& d : out) d.delay_steps = settings_.per_hop_delay_steps;
    return out;
  }
  const std::size_t n = trackers + 1;
  const auto at = [&](std::size_t i) -> const Vec2& { return i == 0 ? relay_m : trackers_m[i - 1]; };
  // This step's links. Each link's draw is a hash of (seed, step, i, j): independent of
  // every other link and of the geometry, costs nothing when the link is certain, and
  // needs no generator state (seeding a Mersenne Twister per step cost 2.5 us).
  const std::uint64_t step_key = derive_seed(settings_.seed, static_cast<std::uint64_t>(step));
  std::vector<std::uint8_t> link(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double p = link_delivery_probability(settings_, (at(i) - at(j)).norm());
      std::uint8_t up = p >= 1.0 ? 1 : 0;
      if (p > 0.0 && p < 1.0) {
        const std::uint64_t h = derive_seed(step_key, (static_cast<std::uint64_t>(i) << 32U) | j);
        up = static_cast<double>(h >> 11U) * 0x1.0p-53 < p ? 1 : 0;
      }
      link[i * n + j] = up;
      link[j * n + i] = up;
    }
  }
  // Hops from the relay (breadth-first): the shortest path of surviving links.
  std::vector<int> hops(n, -1);
  std::vector<std::size_t> queue{0};
  queue.reserve(n);
  hops[0] = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t a = queue[head];
    for (std::size_t b = 1; b < n; ++b) {
      if (hops[b] < 0 && link[a * n + b] != 0) {
        hops[b] = hops[a] + 1;
        queue.push_back(b);
      }
    }
  }
  for (std::size_t i = 0; i < trackers; ++i) {
    const int h = hops[i + 1];
    out[i] = h > 0 ? Delivery{true, h, h * settings_.per_hop_delay_steps} : Delivery{false, 0, 0};
  }
  return out;
}

}  // namespace uavrelay::radio
