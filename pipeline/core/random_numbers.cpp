// Seed mixing, Box-Muller normals and the seeded random streams.
#include "core/random_numbers.hpp"

#include <cmath>
#include <numbers>

namespace gnssguard {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t id) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (id + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t uniform_index(std::mt19937_64& engine, std::uint64_t count) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % count;
  std::uint64_t bits = engine();
  while (bits >= limit) bits = engine();
  return bits % count;
}

NormalPair box_muller(double u1, double u2) {
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

double box_muller_cosine(double u1, double u2) {
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double standard_normal(std::mt19937_64& engine) {
  const double u1 = 1.0 - uniform_01(engine);  // (0, 1]: log stays finite
  const double u2 = uniform_01(engine);
  return box_muller_cosine(u1, u2);
}

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream_id)
    : engine_(mix_seed(seed, stream_id)) {}

double RandomStream::normal() {
  if (has_cached_normal_) {
    has_cached_normal_ = false;
    return cached_normal_;
  }
  const double u1 = 1.0 - uniform();  // (0, 1], so the log is finite
  const double u2 = uniform();
  const NormalPair pair = box_muller(u1, u2);
  cached_normal_ = pair.sine;
  has_cached_normal_ = true;
  return pair.cosine;
}

double RandomStream::exponential(double mean) { return -mean * std::log(1.0 - uniform()); }

double indexed_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return unit_interval(mix_seed(mix_seed(seed, stream), index));
}

double indexed_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  const double u1 = 1.0 - indexed_uniform(seed, stream, 2 * index);
  const double u2 = indexed_uniform(seed, stream, 2 * index + 1);
  return box_muller_cosine(u1, u2);
}

}  // namespace gnssguard
