// Window means of a stream (align/window_mean.hpp): what align puts at each fix for the wheel speeds.
#include "align/window_mean.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gnssguard {
namespace {

Eigen::VectorXd times(int count, double step_s) {
  return Eigen::VectorXd::LinSpaced(count, 0.0, (count - 1) * step_s);
}

TEST(WindowMean, ARampAveragesToItsValueAtTheCentre) {
  const Eigen::VectorXd t = times(100, 0.012);
  const Eigen::MatrixXd ramp = 3.0 + 2.0 * t.array();
  const Eigen::VectorXd means = window_means_sorted(t, ramp, 0, Eigen::Vector2d(0.5, 0.777), 0.05);
  EXPECT_NEAR(means[0], 4.0, 1e-12);
  EXPECT_NEAR(means[1], 4.554, 1e-12);
}

TEST(WindowMean, AlternatingSamplesCancelWhereOneSampleDoesNot) {
  // Tick-count noise: +-0.1 from sample to sample. One interpolated sample keeps it, the mean over
  // 0.1 s (8 samples) leaves a few per cent of it.
  const Eigen::VectorXd t = times(200, 0.012);
  Eigen::MatrixXd v(200, 1);
  for (int i = 0; i < 200; ++i) v(i, 0) = 10.0 + (i % 2 == 0 ? 0.1 : -0.1);
  const Eigen::VectorXd q = Eigen::Vector3d(0.6, 1.2, 1.8);
  const Eigen::VectorXd sampled = window_means_sorted(t, v, 0, q, 0.0);
  const Eigen::VectorXd means = window_means_sorted(t, v, 0, q, 0.05);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::abs(sampled[k] - 10.0), 0.1, 1e-9) << k;  // the queries fall on samples
    EXPECT_LT(std::abs(means[k] - 10.0), 0.02) << k;
  }
}

TEST(WindowMean, TheWindowIsClippedToTheStreamAndQueriesOutsideAreNaN) {
  const Eigen::VectorXd t = times(11, 0.1);  // 0 .. 1 s
  const Eigen::MatrixXd ramp = t;
  const Eigen::VectorXd means = window_means_sorted(t, ramp, 0, Eigen::Vector3d(-0.01, 0.02, 1.5), 0.05);
  EXPECT_TRUE(std::isnan(means[0]));
  EXPECT_NEAR(means[1], 0.035, 1e-12);  // the ramp over [0, 0.07]
  EXPECT_TRUE(std::isnan(means[2]));
}

}  // namespace
}  // namespace gnssguard
