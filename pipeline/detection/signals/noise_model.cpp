// The noise-model standard deviations (derivations: docs/noise-models.md).
#include "detection/signals/noise_model.hpp"

#include <algorithm>
#include <cmath>

namespace gnssguard {

NoiseModel at_noise_floor(NoiseModel model) {
  model.position_white_m = std::max(model.position_white_m, kPositionWhiteFloorM);
  model.position_walk_m2ps = std::max(model.position_walk_m2ps, kPositionWalkFloorM2ps);
  model.position_drift_mps = std::max(model.position_drift_mps, kPositionDriftFloorMps);
  model.gyro_noise_rad_per_sqrt_s = std::max(model.gyro_noise_rad_per_sqrt_s, kGyroNoiseFloorRadPerSqrtS);
  return model;
}

NoiseModel scaled_noise(NoiseModel model, double factor) {
  for (double* sigma : {&model.position_white_m, &model.position_drift_mps, &model.speed_scale_error,
                        &model.gyro_noise_rad_per_sqrt_s, &model.gyro_bias_error_radps,
                        &model.gyro_scale_error, &model.timing_error_s, &model.hold_release_m}) {
    *sigma *= factor;
  }
  model.position_walk_m2ps *= factor * factor;
  return model;
}

double position_difference_variance_m2(const NoiseModel& model, double span_s) {
  const double span = std::max(span_s, 0.0), drift_m = model.position_drift_mps * span;
  return 2.0 * model.position_white_m * model.position_white_m + model.position_walk_m2ps * span +
         drift_m * drift_m;
}

double step_residual_sigma_m(const NoiseModel& model, double speed_mps, double dt_s) {
  const double scale_m = model.speed_scale_error * std::abs(speed_mps) * dt_s;
  return std::sqrt(position_difference_variance_m2(model, dt_s) + scale_m * scale_m);
}

double course_sigma_rad(const NoiseModel& model, double speed_mps, double baseline_s) {
  // Below standstill speed the baseline is shorter than the noise: the course is undefined.
  const double baseline_m = std::max(std::abs(speed_mps), model.standstill_speed_mps) * baseline_s;
  return std::sqrt(position_difference_variance_m2(model, baseline_s)) / baseline_m;
}

double yaw_integral_sigma_rad(const NoiseModel& model, double window_s, double turn_rad) {
  const double walk = model.gyro_noise_rad_per_sqrt_s * model.gyro_noise_rad_per_sqrt_s * window_s;
  const double bias = model.gyro_bias_error_radps * window_s;
  const double scale = model.gyro_scale_error * turn_rad;
  return std::sqrt(walk + bias * bias + scale * scale);
}

double heading_residual_sigma_rad(const NoiseModel& model, double start_speed_mps, double end_speed_mps,
                                  double baseline_s, double window_s, double turn_rad) {
  const double start = course_sigma_rad(model, start_speed_mps, baseline_s);
  const double end = course_sigma_rad(model, end_speed_mps, baseline_s);
  const double yaw = yaw_integral_sigma_rad(model, window_s, turn_rad);
  return std::sqrt(start * start + end * end + yaw * yaw);
}

DisplacementSigma displacement_residual_sigma_m(const NoiseModel& model, double distance_m, double window_s,
                                                double baseline_s, double turn_rad, double speed_change_mps) {
  const double position = position_difference_variance_m2(model, window_s);
  const double scale_m = model.speed_scale_error * distance_m;
  const double timing_m = model.timing_error_s * speed_change_mps;
  // The dead-reckoned path leaves the start course with a heading error that grows over the
  // window; its mean over the window is what displaces the end point: half the integral's sigma
  // for bias and scale (linear growth), 1/sqrt(3) for the random walk.
  const double course = course_sigma_rad(model, distance_m / std::max(window_s, 1e-9), baseline_s);
  const double walk = model.gyro_noise_rad_per_sqrt_s * model.gyro_noise_rad_per_sqrt_s * window_s / 3.0;
  const double bias = 0.5 * model.gyro_bias_error_radps * window_s;
  const double scale = 0.5 * model.gyro_scale_error * turn_rad;
  const double heading_var = course * course + walk + bias * bias + scale * scale;
  return {std::sqrt(position + scale_m * scale_m + timing_m * timing_m),
          std::sqrt(position + distance_m * distance_m * heading_var)};
}

}  // namespace gnssguard
