// The Clopper-Pearson interval against values computed independently (closed forms at the ends,
// scipy.stats.beta.ppf for the middle).
#include "stats/proportion_interval.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace gnssguard {
namespace {

TEST(ProportionInterval, NoneOfFiftyHasTheClosedFormUpperBound) {
  const ProportionInterval interval = proportion_interval(0, 50);
  EXPECT_DOUBLE_EQ(interval.estimate, 0.0);
  EXPECT_DOUBLE_EQ(interval.lower, 0.0);
  EXPECT_NEAR(interval.upper, 1.0 - std::pow(0.025, 1.0 / 50.0), 1e-12);  // 0.07112
}

TEST(ProportionInterval, AllOfFiftyHasTheClosedFormLowerBound) {
  const ProportionInterval interval = proportion_interval(50, 50);
  EXPECT_DOUBLE_EQ(interval.estimate, 1.0);
  EXPECT_NEAR(interval.lower, std::pow(0.025, 1.0 / 50.0), 1e-12);  // 0.92888
  EXPECT_DOUBLE_EQ(interval.upper, 1.0);
}

TEST(ProportionInterval, HalfOfFiftyMatchesTheBetaQuantiles) {
  // beta.ppf(0.025, 25, 26) = 0.3552729971299086, beta.ppf(0.975, 26, 25) = 0.6447270028700913
  const ProportionInterval interval = proportion_interval(25, 50);
  EXPECT_DOUBLE_EQ(interval.estimate, 0.5);
  EXPECT_NEAR(interval.lower, 0.3552729971299086, 1e-10);
  EXPECT_NEAR(interval.upper, 0.6447270028700913, 1e-10);
}

TEST(ProportionInterval, WithoutTrialsIsNanInTheWholeRange) {
  const ProportionInterval interval = proportion_interval(0, 0);
  EXPECT_TRUE(std::isnan(interval.estimate));
  EXPECT_DOUBLE_EQ(interval.lower, 0.0);
  EXPECT_DOUBLE_EQ(interval.upper, 1.0);
}

TEST(ProportionInterval, RejectsMoreSuccessesThanTrials) {
  EXPECT_THROW(proportion_interval(3, 2), NumericError);
  EXPECT_THROW(proportion_interval(1, 2, 1.0), NumericError);
}

}  // namespace
}  // namespace gnssguard
