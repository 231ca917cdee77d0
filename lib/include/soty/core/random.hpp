#pragma once
// Portable seeded random draws. std::*_distribution differ between standard libraries, so
// seeded results (simulated logs, weight initialisation, sampling) use these instead.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace soty {

using Rng = std::mt19937_64;

/// Uniform in [0, 1) with 53 random bits.
inline double Uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
/// Uniform in [lo, hi).
inline double Uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * Uniform01(rng); }
/// Uniform integer in [0, n), n > 0 (rejection sampling, no modulo bias).
inline std::uint64_t UniformIndex(Rng& rng, std::uint64_t n) {
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t r;
  do r = rng();
  while (r >= limit);
  return r % n;
}
/// Standard normal (Box-Muller, one value per call).
inline double Normal(Rng& rng, double mean = 0.0, double stddev = 1.0) {
  double u1 = Uniform01(rng);
  if (u1 <= 0.0) u1 = 0x1.0p-53;
  const double u2 = Uniform01(rng);
  return mean + stddev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace soty
