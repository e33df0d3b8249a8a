// The rear-wheel speed difference as a heading-rate source: the rear axle does not steer, so its
// wheels differ by the heading rate x the track width (the outer wheel faster), plus the tyres'
// rolling-radius difference (a fraction of a percent) x the speed. A turn right (clockwise, +)
// drives the left wheel faster: rate = (left - right) / track width.
#pragma once

#include "detection/heading/heading_state.hpp"

namespace gnssguard {

struct WheelSpeedSourceOptions {
  double track_width_m = 1.6;  ///< rear track of a passenger car (1.5-1.6 m; the synthetic car's 1.6)
  double radius_difference_prior_sigma = 0.003;  ///< tyres a fraction of a percent apart
  double max_radius_difference = 0.01;
  double radius_difference_walk_per_sqrt_s = 1e-6;
  /// White noise of the rate, learnt per drive between the bounds (the wheel-speed quantum and the
  /// wheels' own noise over the track width).
  double noise_sigma_radps = 0.03;
  double min_noise_sigma_radps = 0.002;
  double max_noise_sigma_radps = 0.2;
};

/// The rate the wheels read, rad/s clockwise: (left - right) / track width.
double wheel_speed_rate_radps(double rear_left_mps, double rear_right_mps, const WheelSpeedSourceOptions& o);

/// The predicted wheel rate (the yaw rate plus the radius difference x speed / track) and its Jacobian.
SourcePrediction predict_wheel_speed_rate_radps(const HeadingState::Vector& x, double speed_mps,
                                                const WheelSpeedSourceOptions& options);

}  // namespace gnssguard
