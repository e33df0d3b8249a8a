// The gyro as a heading-rate source: the down-axis rate (a phone's projected on gravity, or a car's
// IMU) reads the true rate x (1 + scale error) + bias + wobble + white noise. The wobble is a phone
// vibrating in its mount (first-order Gauss-Markov, about 0.045 rad/s with a 1 s correlation), which
// integrates to degrees of heading in seconds: the reason no single gyro should decide the heading.
#pragma once

#include "detection/heading/heading_state.hpp"

namespace gnssguard {

struct GyroSourceOptions {
  double bias_prior_sigma_radps = 0.01;  ///< a phone's bias is about 0.1 deg/s; cars differ
  double bias_walk_radps_per_sqrt_s = 2e-5;
  double scale_prior_sigma = 0.15;      ///< phones show 10-20 % apparent scale error
  double scale_walk_per_sqrt_s = 2e-3;  ///< a phone moving in its mount
  /// A phone's wobble; a car's IMU has far less (set it so there: the cross-checks cannot tell the
  /// wobble's level from the white noise, which is what they learn).
  double wobble_radps = 0.045;
  double wobble_correlation_s = 1.0;
  /// White noise per sample, learnt per drive from the cross-checks between these bounds.
  double noise_sigma_radps = 0.005;
  double min_noise_sigma_radps = 0.001;
  double max_noise_sigma_radps = 0.05;
};

/// The gyro's predicted reading and its Jacobian against the state.
SourcePrediction predict_gyro_radps(const HeadingState::Vector& x);

}  // namespace gnssguard
