// Seeded random numbers for the synthetic data: explicit mt19937_64 streams, uniform from raw bits and
// Box-Muller normals, so the same seed gives the same bytes with any standard library.
#pragma once

#include <cstdint>
#include <random>

namespace gnssguard::synth {

/// One independent random stream. Each model owns its own stream (derived from the run seed and a
/// stream id) so that changing one model's draws does not shift every other model's noise.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream_id);

  /// Uniform in [0, 1) from the top 53 bits of one draw.
  double uniform();
  /// Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  /// Standard normal by Box-Muller (the second value of each pair is cached).
  double normal();
  /// Exponential with the given mean.
  double exponential(double mean);
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

/// A first-order Gauss-Markov process (Gelb, Applied Optimal Estimation, 1974, ch. 3): stationary
/// standard deviation `sigma`, correlation time `tau_s`; exact discretisation for any step.
class GaussMarkov {
 public:
  GaussMarkov(double sigma, double tau_s, Rng& rng);
  /// Advances by dt_s and returns the new value.
  double step(double dt_s, Rng& rng);
  double value() const { return value_; }

 private:
  double sigma_;
  double tau_s_;
  double value_;
};

/// A Gauss-Markov process passed through a first-order low-pass (a second-order Gauss-Markov
/// process): the same metre-level slow wander, but smooth from one 100 ms epoch to the next, as GNSS
/// position biases are (their fix-to-fix change is millimetres on the real segment).
class SmoothGaussMarkov {
 public:
  SmoothGaussMarkov(double sigma, double tau_s, double smoothing_s, Rng& rng);
  double step(double dt_s, Rng& rng);
  double value() const { return value_; }

 private:
  GaussMarkov driver_;
  double smoothing_s_;
  double value_;
};

/// Uniform in [0, 1) that depends only on (seed, stream, index): sample timing that does not shift
/// when a segment boundary moves.
double indexed_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);
/// Standard normal from (seed, stream, index) by Box-Muller.
double indexed_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

/// A 64-bit mix of seed and id (SplitMix64 finaliser), for seeding streams and naming dongles.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t id);

}  // namespace gnssguard::synth
