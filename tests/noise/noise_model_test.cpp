// The noise-model sigmas against hand-computed values, and the fit recovering the noise of a
// simulated drive it was generated with.
#include "detection/signals/noise_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "detection/detectors/step_distance/step_detectors.hpp"
#include "detection/noise/noise_fit.hpp"
#include "monitor/simulated_drive.hpp"

namespace gnssguard {
namespace {

NoiseModel hand_model() {
  NoiseModel m;
  m.position_white_m = 0.02;
  m.position_walk_m2ps = 0.001;
  m.position_drift_mps = 0.05;
  m.speed_scale_error = 0.01;
  m.gyro_noise_rad_per_sqrt_s = 0.002;
  m.gyro_bias_error_radps = 0.001;
  m.gyro_scale_error = 0.1;
  return m;
}

TEST(NoiseModel, SigmasAreTheDerivedSumsOfVariances) {
  const NoiseModel m = hand_model();
  // 2 x 0.02^2 + 0.001 x 0.1 + (0.05 x 0.1)^2 = 8e-4 + 1e-4 + 2.5e-5
  EXPECT_NEAR(position_difference_variance_m2(m, 0.1), 9.25e-4, 1e-12);
  // + (0.01 x 10 m/s x 0.1 s)^2 = 1e-4
  EXPECT_NEAR(step_residual_sigma_m(m, 10.0, 0.1), std::sqrt(1.025e-3), 1e-12);
  const double course = std::sqrt(position_difference_variance_m2(m, 0.3)) / (10.0 * 0.3);
  EXPECT_NEAR(course_sigma_rad(m, 10.0, 0.3), course, 1e-12);
  // The scale term dominates a sharp turn: 0.1 x 0.5 rad.
  const double yaw = std::sqrt(0.002 * 0.002 * 1.0 + 0.001 * 0.001 + 0.05 * 0.05);
  EXPECT_NEAR(yaw_integral_sigma_rad(m, 1.0, 0.5), yaw, 1e-12);
  EXPECT_NEAR(heading_residual_sigma_rad(m, 10.0, 10.0, 0.3, 1.0, 0.5),
              std::sqrt(2 * course * course + yaw * yaw), 1e-12);
  const DisplacementSigma d = displacement_residual_sigma_m(m, 10.0, 1.0, 0.3, 0.0);
  EXPECT_NEAR(d.along_m, std::sqrt(position_difference_variance_m2(m, 1.0) + 0.01), 1e-12);
  EXPECT_GT(d.cross_m, d.along_m);  // the start course's error moves the end point sideways
  // Standing: the course is that of the standstill speed, not infinite.
  EXPECT_TRUE(std::isfinite(course_sigma_rad(m, 0.0, 0.3)));
}

TEST(NoiseModel, NonNegativeLeastSquaresDropsATermThatWouldBeNegative) {
  Eigen::MatrixXd x(4, 2);
  x << 1, 0, 1, 1, 1, 2, 1, 3;
  const Eigen::VectorXd y = (Eigen::VectorXd(4) << 3.0, 2.0, 1.0, 0.0).finished();  // slope -1: not allowed
  const Eigen::VectorXd b = non_negative_least_squares(x, y);
  EXPECT_NEAR(b[0], 1.5, 1e-12);  // the mean, with the slope held at 0
  EXPECT_EQ(b[1], 0.0);
}

TEST(NoiseFit, RecoversTheWhiteNoiseOfASimulatedDriveAndItsStepSigmaNormalisesTheResidual) {
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 300.0;
  drive.position_white_m = 0.02;
  drive.position_walk_m2ps = 0.0;
  drive.seed = 5;
  const DetectorInput input = testing::simulated_drive(drive);
  MotionOptions motion;
  motion.speed_scale = fit_speed_scale(input, 0, input.fix_count() - 1);
  motion.gyro_bias_radps = estimate_gyro_bias_radps(input, motion, 0, input.fix_count() - 1);
  EXPECT_NEAR(motion.speed_scale, 1.0 / 0.99, 1e-3);
  const NoiseFit fit = fit_noise_model({input}, motion);
  EXPECT_NEAR(fit.model.position_white_m, 0.02, 0.002);
  EXPECT_LT(std::sqrt(position_difference_variance_m2(fit.model, 1.0)), 0.035);  // no walk or drift to find
  EXPECT_LT(fit.model.gyro_bias_error_radps, 2e-3);

  // The step residual against CAN x scale x dt, divided by the fitted sigma, has unit variance.
  DetectorInput with_prediction = input;
  with_prediction.predicted_step_m.resize(input.fix_count());
  for (Eigen::Index i = 0; i + 1 < input.fix_count(); ++i) {
    with_prediction.predicted_step_m[i] =
        motion.speed_scale * 0.5 * (input.can_speed_mps[i] + input.can_speed_mps[i + 1]) * input.dt_s[i];
  }
  with_prediction.predicted_step_m[input.fix_count() - 1] = NAN;
  StepResidualOptions steps;
  steps.noise = fit.model;
  const Eigen::VectorXd z = scored_step_residuals(with_prediction, steps);
  double sum = 0, count = 0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (std::isfinite(z[i])) sum += z[i] * z[i], ++count;
  }
  EXPECT_NEAR(sum / count, 1.0, 0.1);
}

}  // namespace
}  // namespace gnssguard
