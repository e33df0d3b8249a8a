// Tests of the one percentile definition on hand-computed sets.
#include "stats/percentile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace gnssguard {
namespace {

TEST(Percentile, InterpolatesLinearlyBetweenOrderStatistics) {
  // sorted: 1 2 4 8 (n = 4); p = 25 -> h = 0.75 -> 1 + 0.75 * (2 - 1) = 1.75
  const std::vector<double> values = {8.0, 1.0, 4.0, 2.0};
  EXPECT_DOUBLE_EQ(finite_percentile(values, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(finite_percentile(values, 25.0), 1.75);
  EXPECT_DOUBLE_EQ(finite_percentile(values, 50.0), 3.0);  // h = 1.5: midpoint of 2 and 4
  EXPECT_DOUBLE_EQ(finite_percentile(values, 90.0), 6.8);  // h = 2.7: 4 + 0.7 * 4
  EXPECT_DOUBLE_EQ(finite_percentile(values, 100.0), 8.0);
}

TEST(Percentile, SkipsNanAndInfinities) {
  const std::vector<double> values = {NAN, 3.0, INFINITY, 1.0, -INFINITY, 2.0};
  EXPECT_DOUBLE_EQ(finite_percentile(values, 50.0), 2.0);
  EXPECT_DOUBLE_EQ(finite_percentile(values, 100.0), 3.0);
}

TEST(Percentile, IsNanWhenNoValueIsFinite) {
  EXPECT_TRUE(std::isnan(finite_percentile(std::vector<double>{}, 50.0)));
  EXPECT_TRUE(std::isnan(finite_percentile(std::vector<double>{NAN, INFINITY}, 50.0)));
}

TEST(Percentile, EigenVectorsGiveTheSameValueAsSpans) {
  Eigen::VectorXd values(5);
  values << 0.4, NAN, 0.1, 0.3, 0.2;
  EXPECT_DOUBLE_EQ(finite_percentile(values, 50.0), 0.25);
  EXPECT_DOUBLE_EQ(finite_percentile(values, 50.0),
                   finite_percentile(std::vector<double>{0.4, NAN, 0.1, 0.3, 0.2}, 50.0));
}

}  // namespace
}  // namespace gnssguard
