#pragma once
// Seeded, portable random numbers. Libraries never own a global generator: every
// random draw takes an `Rng&` passed in by the caller (DEVELOPERS.md principle 4).
//
// std::mt19937_64 is specified bit for bit by the standard, but the std::*_distribution
// adaptors are not, so the draws below are our own: the same seed gives the same
// bytes with any conforming standard library.
#include <cstdint>
#include <random>

namespace uavrelay {

/// SplitMix64 finaliser: mixes a 64-bit value; used to derive independent seeds.
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t x) noexcept;

/// Derives a child seed from a parent seed and a stream index (scenario, run, UAV id).
[[nodiscard]] std::uint64_t derive_seed(std::uint64_t parent, std::uint64_t stream) noexcept;

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(splitmix64(seed)) {}

  /// Raw 64 random bits.
  std::uint64_t bits() { return engine_(); }
  /// Uniform on [0, 1) with 53 random bits.
  double uniform01();
  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [0, n), unbiased (rejection sampling). Precondition: n > 0.
  std::uint64_t index(std::uint64_t n);
  /// Standard normal draw (Marsaglia polar method, one cached spare).
  double normal();
  /// Normal with the given mean and standard deviation.
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace uavrelay
