// Tests of the one random-number source: the seed mixing, the streams and the Box-Muller normals.
#include "core/random_numbers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gnssguard {
namespace {

TEST(RandomNumbers, MixSeedIsTheSplitMix64Finaliser) {
  // SplitMix64 seeded with 0 outputs 0xe220a8397b1dcdaf then 0x6e789e6aa1b965f4 (Vigna's
  // reference splitmix64.c); mix_seed(0, id) is its (id + 1)-th output.
  EXPECT_EQ(mix_seed(0, 0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(mix_seed(0, 1), 0x6E789E6AA1B965F4ULL);
}

TEST(RandomNumbers, StreamsAreEnginesSeededWithTheMixedSeed) {
  RandomStream stream(42, 7);
  std::mt19937_64 engine(mix_seed(42, 7));
  EXPECT_EQ(stream.bits(), engine());
  EXPECT_EQ(stream.uniform(), unit_interval(engine()));
  EXPECT_NE(RandomStream(42, 7).bits(), RandomStream(42, 8).bits());
}

TEST(RandomNumbers, StreamNormalsComeInBoxMullerPairs) {
  RandomStream stream(3, 1);
  std::mt19937_64 engine(mix_seed(3, 1));
  const double u1 = 1.0 - unit_interval(engine());
  const double u2 = unit_interval(engine());
  const double radius = std::sqrt(-2.0 * std::log(u1));
  EXPECT_DOUBLE_EQ(stream.normal(), radius * std::cos(2.0 * std::numbers::pi * u2));
  EXPECT_DOUBLE_EQ(stream.normal(), radius * std::sin(2.0 * std::numbers::pi * u2));  // cached partner
  EXPECT_EQ(box_muller(u1, u2).cosine, box_muller_cosine(u1, u2));
}

TEST(RandomNumbers, IndexedDrawsDependOnlyOnSeedStreamAndIndex) {
  const double later = indexed_uniform(5, 2, 1000);
  EXPECT_EQ(indexed_uniform(5, 2, 0), unit_interval(mix_seed(mix_seed(5, 2), 0)));
  EXPECT_EQ(indexed_uniform(5, 2, 1000), later);
  EXPECT_NE(indexed_uniform(5, 3, 1000), later);
  EXPECT_EQ(indexed_normal(5, 2, 4),
            box_muller_cosine(1.0 - indexed_uniform(5, 2, 8), indexed_uniform(5, 2, 9)));
}

TEST(RandomNumbers, UniformIndexStaysBelowTheCount) {
  std::mt19937_64 engine(1);
  for (int k = 0; k < 1000; ++k) EXPECT_LT(uniform_index(engine, 3), 3u);
}

}  // namespace
}  // namespace gnssguard
