// The GPD's survival and quantile functions, and the probability-weighted-moment fit recovering
// known parameters from samples drawn from the distribution.
#include "stats/generalized_pareto.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"

namespace gnssguard {
namespace {

/// n draws from GPD(shape, scale) by inverting the survival function at uniform probabilities.
Eigen::VectorXd gpd_sample(double shape, double scale, int n, unsigned seed) {
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const GeneralizedPareto gpd{shape, scale};
  Eigen::VectorXd sample(n);
  for (int i = 0; i < n; ++i) sample[i] = gpd.upper_quantile(1.0 - uniform(generator));
  return sample;
}

TEST(GeneralizedPareto, QuantileInvertsTheSurvivalFunction) {
  for (const double shape : {-0.3, 0.0, 0.25}) {
    const GeneralizedPareto gpd{shape, 0.7};
    for (const double p : {0.5, 1e-2, 1e-5})
      EXPECT_NEAR(gpd.survival(gpd.upper_quantile(p)), p, 1e-12 * (1.0 + 1.0 / p) * p) << shape;
  }
}

TEST(GeneralizedPareto, ZeroShapeIsTheExponential) {
  const GeneralizedPareto gpd{0.0, 2.0};
  EXPECT_NEAR(gpd.survival(3.0), std::exp(-1.5), 1e-15);
  EXPECT_NEAR(gpd.upper_quantile(0.01), 2.0 * std::log(100.0), 1e-12);
}

TEST(GeneralizedPareto, BoundedTailHasNoMassBeyondItsEnd) {
  const GeneralizedPareto gpd{-0.5, 1.0};  // ends at scale / -shape = 2
  EXPECT_EQ(gpd.survival(2.5), 0.0);
  EXPECT_GT(gpd.survival(1.9), 0.0);
}

TEST(GeneralizedParetoFit, RecoversTheParametersOfAKnownGpdSample) {
  // 20000 draws: PWM standard errors are about 0.01 in shape and 1 % in scale (Hosking and Wallis 1987, table
  // 2).
  for (const double shape : {-0.2, 0.0, 0.2}) {
    const GeneralizedPareto fit = fit_generalized_pareto_pwm(gpd_sample(shape, 0.5, 20000, 11));
    EXPECT_NEAR(fit.shape, shape, 0.04) << shape;
    EXPECT_NEAR(fit.scale, 0.5, 0.025) << shape;
  }
}

TEST(GeneralizedParetoFit, SmallSampleQuantileIsNearTheTrueOne) {
  // 40 run maxima, as a few minutes of validation give: the fitted 1 % quantile within 35 % of the truth.
  const GeneralizedPareto truth{0.1, 1.0};
  const GeneralizedPareto fit = fit_generalized_pareto_pwm(gpd_sample(0.1, 1.0, 40, 5));
  EXPECT_NEAR(fit.upper_quantile(0.01) / truth.upper_quantile(0.01), 1.0, 0.35);
}

TEST(GeneralizedParetoFit, RefusesTooFewNegativeOrIdenticalExcesses) {
  EXPECT_THROW(fit_generalized_pareto_pwm(Eigen::VectorXd::Constant(1, 1.0)), NumericError);
  EXPECT_THROW(fit_generalized_pareto_pwm(Eigen::VectorXd::Constant(5, 1.0)), NumericError);
  EXPECT_THROW(fit_generalized_pareto_pwm((Eigen::VectorXd(3) << 1.0, -0.5, 2.0).finished()), NumericError);
  EXPECT_THROW(fit_generalized_pareto_pwm((Eigen::VectorXd(3) << 1.0, NAN, 2.0).finished()), NumericError);
}

}  // namespace
}  // namespace gnssguard
