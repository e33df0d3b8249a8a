// Explicitly seeded random numbers built from raw std::mt19937_64 bits, so the values do not depend
// on a standard library's distributions: weight initialisation, shuffling, and (through
// synth/random.hpp) the synthetic sensors.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace gnssguard {

/// Uniform in [0, 1) from the top 53 bits of 64 random bits.
inline double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// Uniform in [0, 1) from one engine draw.
inline double uniform_01(std::mt19937_64& engine) { return unit_interval(engine()); }

/// Uniform in [lower, upper).
inline double uniform_between(std::mt19937_64& engine, double lower, double upper) {
  return lower + (upper - lower) * uniform_01(engine);
}

/// Uniform integer in [0, count) by rejection, so it is unbiased and identical everywhere.
inline std::uint64_t uniform_index(std::mt19937_64& engine, std::uint64_t count) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % count;
  std::uint64_t bits = engine();
  while (bits >= limit) bits = engine();
  return bits % count;
}

/// Standard normal by Box-Muller (one value per two uniforms; the sine partner is dropped to keep
/// the helper stateless).
inline double standard_normal(std::mt19937_64& engine) {
  const double u1 = 1.0 - uniform_01(engine);  // (0, 1]: log stays finite
  const double u2 = uniform_01(engine);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace gnssguard
