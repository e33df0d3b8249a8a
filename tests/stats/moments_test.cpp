// Tests of the mean and the two standard deviations on a hand-computed set.
#include "stats/moments.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace gnssguard {
namespace {

// mean 5, squared deviations 9 1 1 1 0 0 4 16: sum 32
const std::vector<double> kValues = {2, 4, 4, 4, 5, 5, 7, 9};

TEST(Moments, MeanOfAHandComputedSet) { EXPECT_DOUBLE_EQ(mean(kValues), 5.0); }

TEST(Moments, SampleStandardDeviationDividesByNMinusOne) {
  EXPECT_DOUBLE_EQ(sample_standard_deviation(kValues), std::sqrt(32.0 / 7.0));
}

TEST(Moments, PopulationStandardDeviationDividesByN) {
  EXPECT_DOUBLE_EQ(population_standard_deviation(kValues), 2.0);  // sqrt(32 / 8)
}

TEST(Moments, SampleStandardDeviationOfFewerThanTwoValuesIsZero) {
  EXPECT_EQ(sample_standard_deviation(std::vector<double>{3.0}), 0.0);
  EXPECT_EQ(sample_standard_deviation(std::vector<double>{}), 0.0);
}

TEST(Moments, NoValuesHaveNoMeanAndNoPopulationSpread) {
  EXPECT_TRUE(std::isnan(mean(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(population_standard_deviation(std::vector<double>{})));
}

TEST(Moments, MeanAddsInTheOrderEigenDoes) {
  // Values whose sum depends on the order of addition: the evaluation's seed summary was
  // Eigen's VectorXd::mean() and must stay that exact number.
  const std::vector<double> values = {1e16, 1.0, -1e16, 1.0, 3.0, 1e-3, 7.0};
  const Eigen::VectorXd eigen_values = Eigen::Map<const Eigen::VectorXd>(values.data(), 7);
  EXPECT_EQ(mean(values), eigen_values.mean());
  EXPECT_EQ(sample_standard_deviation(values),
            std::sqrt((eigen_values.array() - eigen_values.mean()).square().sum() / 6.0));
}

}  // namespace
}  // namespace gnssguard
