// Tests of the null distributions and the Poisson rate bound against published table values.
#include "stats/distributions.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace gnssguard {
namespace {

TEST(Distributions, ChiSquareUpperQuantileMatchesTables) {
  // Abramowitz and Stegun table 26.8: chi-square 0.95 quantiles.
  EXPECT_NEAR(chi_square_upper_quantile(0.05, 1.0), 3.841459, 1e-6);
  EXPECT_NEAR(chi_square_upper_quantile(0.05, 2.0), 5.991465, 1e-6);
  EXPECT_NEAR(chi_square_upper_quantile(0.01, 10.0), 23.209251, 1e-6);
}

TEST(Distributions, ChiSquareCdfInvertsTheQuantile) {
  const double x = chi_square_upper_quantile(1e-9, 20.0);
  EXPECT_NEAR(1.0 - chi_square_cdf(x, 20.0), 1e-9, 1e-15);
  EXPECT_EQ(chi_square_cdf(-1.0, 3.0), 0.0);
}

TEST(Distributions, NormalUpperQuantileOfFivePercentIs1Point645) {
  EXPECT_NEAR(normal_upper_quantile(0.05), 1.644854, 1e-6);
}

TEST(Distributions, PoissonBoundWithNoEventsIsMinusLnAlphaOverHours) {
  EXPECT_NEAR(poisson_rate_upper_bound(0, 20.0), -std::log(0.05) / 20.0, 1e-12);
  // Ten clean minutes cannot support a claim below 18 per hour.
  EXPECT_NEAR(poisson_rate_upper_bound(0, 10.0 / 60.0), 17.97, 0.01);
}

TEST(Distributions, PoissonBoundWithEventsUsesChiSquareOf2nPlus2) {
  // Garwood: 3 events -> chi-square(0.95; 8) / 2 = 15.507313 / 2 = 7.753657 events.
  EXPECT_NEAR(poisson_rate_upper_bound(3, 1.0), 7.753657, 1e-6);
}

TEST(Distributions, BadArgumentsThrow) {
  EXPECT_THROW(poisson_rate_upper_bound(0, 0.0), NumericError);
  EXPECT_THROW(chi_square_upper_quantile(0.0, 2.0), NumericError);
  EXPECT_THROW(chi_square_upper_quantile(0.5, 0.0), NumericError);
}

}  // namespace
}  // namespace gnssguard
