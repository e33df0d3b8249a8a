// Seeded random streams and the Gauss-Markov process used by the synthetic sensor models.
#include "synth/random.hpp"

#include <cmath>
#include <numbers>

#include "core/random_numbers.hpp"

namespace gnssguard::synth {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t id) {
  // SplitMix64 (Steele, Lea, Flood 2014) finaliser over seed and id.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (id + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double indexed_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return unit_interval(mix_seed(mix_seed(seed, stream), index));
}

double indexed_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  const double u1 = 1.0 - indexed_uniform(seed, stream, 2 * index);
  const double u2 = indexed_uniform(seed, stream, 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Rng::Rng(std::uint64_t seed, std::uint64_t stream_id) : engine_(mix_seed(seed, stream_id)) {}

double Rng::uniform() { return unit_interval(engine_()); }

double Rng::normal() {
  if (has_cached_normal_) {
    has_cached_normal_ = false;
    return cached_normal_;
  }
  const double u1 = 1.0 - uniform();  // (0, 1], so the log is finite
  const double u2 = uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  cached_normal_ = radius * std::sin(angle);
  has_cached_normal_ = true;
  return radius * std::cos(angle);
}

double Rng::exponential(double mean) { return -mean * std::log(1.0 - uniform()); }

GaussMarkov::GaussMarkov(double sigma, double tau_s, Rng& rng)
    : sigma_(sigma), tau_s_(tau_s), value_(sigma * rng.normal()) {}

double GaussMarkov::step(double dt_s, Rng& rng) {
  const double phi = std::exp(-dt_s / tau_s_);
  value_ = phi * value_ + sigma_ * std::sqrt(1.0 - phi * phi) * rng.normal();
  return value_;
}

SmoothGaussMarkov::SmoothGaussMarkov(double sigma, double tau_s, double smoothing_s, Rng& rng)
    : driver_(sigma, tau_s, rng), smoothing_s_(smoothing_s), value_(driver_.value()) {}

double SmoothGaussMarkov::step(double dt_s, Rng& rng) {
  const double target = driver_.step(dt_s, rng);
  value_ += (target - value_) * (1.0 - std::exp(-dt_s / smoothing_s_));
  return value_;
}

}  // namespace gnssguard::synth
