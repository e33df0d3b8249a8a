// The noise-model sigmas against hand-computed values, the fit recovering the noise of a
// simulated drive it was generated with, and the fit's lean storage giving the results, to the
// bit, of the straightforward one it replaced (a design matrix of per-sample vectors, copied per
// active set).
#include "detection/signals/noise_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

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

// The noise fit as first written: one vector of terms per sample, the whole weighted design matrix,
// and a copy of its active columns decomposed per active set. The reference for the lean fit.
Eigen::VectorXd reference_non_negative_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::Index columns = x.cols();
  Eigen::VectorXd best = Eigen::VectorXd::Zero(columns);
  double best_cost = y.squaredNorm();
  for (unsigned mask = 1; mask < (1u << columns); ++mask) {
    std::vector<Eigen::Index> active;
    for (Eigen::Index c = 0; c < columns; ++c) {
      if (mask & (1u << c)) active.push_back(c);
    }
    Eigen::MatrixXd sub(x.rows(), static_cast<Eigen::Index>(active.size()));
    for (std::size_t a = 0; a < active.size(); ++a) sub.col(static_cast<Eigen::Index>(a)) = x.col(active[a]);
    const Eigen::VectorXd b = sub.colPivHouseholderQr().solve(y);
    if ((b.array() < 0).any() || !b.allFinite()) continue;
    const double cost = (sub * b - y).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.setZero();
      for (std::size_t a = 0; a < active.size(); ++a) best[active[a]] = b[static_cast<Eigen::Index>(a)];
    }
  }
  return best;
}

struct ReferenceSamples {
  std::vector<double> target;
  std::vector<std::vector<double>> features;
  std::vector<std::size_t> group;
  Eigen::VectorXd fit() const {
    std::vector<double> sum(*std::max_element(group.begin(), group.end()) + 1, 0.0), count(sum.size(), 0.0);
    for (std::size_t i = 0; i < target.size(); ++i) sum[group[i]] += target[i], ++count[group[i]];
    Eigen::MatrixXd x(static_cast<Eigen::Index>(target.size()),
                      static_cast<Eigen::Index>(features.front().size()));
    Eigen::VectorXd y(static_cast<Eigen::Index>(target.size()));
    for (std::size_t i = 0; i < target.size(); ++i) {
      const double mean = sum[group[i]] / count[group[i]];
      const double w = mean > 0 ? 1.0 / mean : 0.0;
      const auto row = static_cast<Eigen::Index>(i);
      for (std::size_t c = 0; c < features[i].size(); ++c)
        x(row, static_cast<Eigen::Index>(c)) = w * features[i][c];
      y[row] = w * target[i];
    }
    return reference_non_negative_least_squares(x, y);
  }
};

NoiseModel reference_noise_fit(const std::vector<DetectorInput>& trusted, const MotionOptions& motion) {
  const NoiseFitOptions options;
  ReferenceSamples displacement;
  for (std::size_t g = 0; g < options.displacement_lags_s.size(); ++g) {
    const double lag_s = options.displacement_lags_s[g];
    MotionOptions at_lag = motion;
    at_lag.window_s = lag_s;
    for (const DetectorInput& input : trusted) {
      const DisplacementResiduals r = displacement_residuals(input, at_lag);
      for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
        if (!std::isfinite(r.along_m[i]) || !(r.distance_m[i] >= options.min_distance_m)) continue;
        displacement.group.push_back(g);
        displacement.target.push_back(r.along_m[i] * r.along_m[i]);
        displacement.features.push_back({2.0, lag_s, lag_s * lag_s, r.distance_m[i] * r.distance_m[i]});
      }
    }
  }
  NoiseModel model;
  const Eigen::VectorXd position = displacement.fit();
  model.position_white_m = std::sqrt(position[0]);
  model.position_walk_m2ps = position[1];
  model.position_drift_mps = std::sqrt(position[2]);
  model.speed_scale_error = std::sqrt(position[3]);
  ReferenceSamples heading;
  for (std::size_t g = 0; g < options.heading_windows_s.size(); ++g) {
    const double window_s = options.heading_windows_s[g];
    MotionOptions at_window = motion;
    at_window.window_s = window_s;
    for (const DetectorInput& input : trusted) {
      const HeadingResiduals r = heading_residuals(input, at_window);
      for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
        if (!std::isfinite(r.residual_rad[i])) continue;
        const double start = course_sigma_rad(model, r.start_speed_mps[i], motion.course_baseline_s);
        const double end = course_sigma_rad(model, r.end_speed_mps[i], motion.course_baseline_s);
        heading.group.push_back(g);
        heading.target.push_back(r.residual_rad[i] * r.residual_rad[i] - start * start - end * end);
        heading.features.push_back({window_s, window_s * window_s, r.turn_rad[i] * r.turn_rad[i]});
      }
    }
  }
  const Eigen::VectorXd gyro = heading.fit();
  model.gyro_noise_rad_per_sqrt_s = std::sqrt(gyro[0]);
  model.gyro_bias_error_radps = std::sqrt(gyro[1]);
  model.gyro_scale_error = std::sqrt(gyro[2]);
  return model;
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

TEST(NoiseModel, NonNegativeLeastSquaresInPlaceEqualsTheCopyingOneToTheBit) {
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(1001, 4);  // an odd row count: columns that start off the vector alignment
  Eigen::VectorXd y(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    x.row(i) << 1.0, 0.01 * static_cast<double>(i), normal(random), normal(random) * normal(random);
    y[i] = 2.0 + 0.03 * static_cast<double>(i) - 0.5 * x(i, 2) + 0.1 * normal(random);  // one term negative
  }
  const Eigen::VectorXd lean = non_negative_least_squares(x, y);
  const Eigen::VectorXd reference = reference_non_negative_least_squares(x, y);
  EXPECT_EQ(lean[2], 0.0);
  for (Eigen::Index c = 0; c < x.cols(); ++c) EXPECT_EQ(lean[c], reference[c]) << "column " << c;
}

TEST(NoiseFit, EqualsTheFitOnPerSampleVectorsToTheBit) {
  std::vector<DetectorInput> drives;
  for (const unsigned seed : {3u, 11u}) {
    testing::SimulatedDriveOptions drive;
    drive.duration_s = 120.0;
    drive.position_white_m = 0.03;
    drive.seed = seed;
    drives.push_back(testing::simulated_drive(drive));
  }
  MotionOptions motion;
  motion.speed_scale = fit_speed_scale(drives[0], 0, drives[0].fix_count() - 1);
  motion.gyro_bias_radps = estimate_gyro_bias_radps(drives[0], motion, 0, drives[0].fix_count() - 1);
  const NoiseModel lean = fit_noise_model(drives, motion).model;
  // The old fit had no floors; fit_noise_model applies them to what it fitted.
  const NoiseModel reference = at_noise_floor(reference_noise_fit(drives, motion));
  EXPECT_GT(lean.position_white_m, 0.0);
  EXPECT_EQ(lean.position_white_m, reference.position_white_m);
  EXPECT_EQ(lean.position_walk_m2ps, reference.position_walk_m2ps);
  EXPECT_EQ(lean.position_drift_mps, reference.position_drift_mps);
  EXPECT_EQ(lean.speed_scale_error, reference.speed_scale_error);
  EXPECT_EQ(lean.gyro_noise_rad_per_sqrt_s, reference.gyro_noise_rad_per_sqrt_s);
  EXPECT_EQ(lean.gyro_bias_error_radps, reference.gyro_bias_error_radps);
  EXPECT_EQ(lean.gyro_scale_error, reference.gyro_scale_error);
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
