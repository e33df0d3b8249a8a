// The tool's one source of random numbers: explicitly seeded std::mt19937_64 engines, uniforms from
// their raw bits and Box-Muller normals, so the values do not depend on a standard library's
// distributions. One seed-mixing scheme (mix_seed) derives every independent stream from a run seed:
// the synthetic models, the attack noise, the initial LSTM weights and the training shuffle each
// draw from their own.
#pragma once

#include <cstdint>
#include <random>

namespace gnssguard {

/// A 64-bit mix of seed and id (the SplitMix64 finaliser: Steele, Lea, Flood 2014), for seeding
/// independent streams and naming synthetic dongles.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t id);

/// Uniform in [0, 1) from the top 53 bits of 64 random bits.
inline double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// Uniform in [0, 1) from one engine draw.
inline double uniform_01(std::mt19937_64& engine) { return unit_interval(engine()); }

/// Uniform in [lower, upper).
inline double uniform_between(std::mt19937_64& engine, double lower, double upper) {
  return lower + (upper - lower) * uniform_01(engine);
}

/// Uniform integer in [0, count) by rejection, so it is unbiased and identical everywhere.
std::uint64_t uniform_index(std::mt19937_64& engine, std::uint64_t count);

/// The two standard normals of Box-Muller from u1 in (0, 1] (so the log is finite) and u2 in [0, 1).
struct NormalPair {
  double cosine;
  double sine;
};
NormalPair box_muller(double u1, double u2);
/// box_muller(u1, u2).cosine without computing the sine (the math library may round a joint
/// sine-and-cosine differently from a lone cosine).
double box_muller_cosine(double u1, double u2);

/// Standard normal by Box-Muller (one value per two uniforms; the sine partner is dropped to keep
/// the helper stateless).
double standard_normal(std::mt19937_64& engine);

/// One independent stream: an engine seeded with mix_seed(seed, stream_id). Each consumer owns its
/// own stream so that changing one model's draws does not shift every other model's noise.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t stream_id);

  /// Uniform in [0, 1) from the top 53 bits of one draw.
  double uniform() { return uniform_01(engine_); }
  /// Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  /// Standard normal by Box-Muller (the sine value of each pair is cached for the next call).
  double normal();
  /// Exponential with the given mean.
  double exponential(double mean);
  std::uint64_t bits() { return engine_(); }
  /// The engine itself, for the helpers above that take one (e.g. uniform_index).
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

/// Uniform in [0, 1) that depends only on (seed, stream, index): sample timing that does not shift
/// when a segment boundary moves.
double indexed_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);
/// Standard normal from (seed, stream, index) by Box-Muller.
double indexed_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

}  // namespace gnssguard
