// The steering angle as a heading-rate source: the bicycle model with understeer (Rajamani,
// "Vehicle Dynamics and Control", 2012, sections 2.2 and 3.5): a road-wheel angle delta =
// (steering-wheel angle - offset) / ratio turns the car at v tan(delta) / (L + K_us v^2), clockwise
// negative for a steering angle positive to the left. Its offset, ratio error (gain) and understeer
// gradient K_us are states learnt within a passenger car's priors: K_us of 0.0035-0.007 rad per
// m/s^2, an offset of a degree or two at the steering wheel, ratios a few percent off nominal.
#pragma once

#include "core/vehicle_geometry.hpp"
#include "detection/heading/heading_state.hpp"

namespace gnssguard {

struct SteeringSourceOptions {
  double steering_ratio = kSteeringRatio;  ///< nominal steering-wheel / road-wheel angle
  double wheelbase_m = kWheelbaseM;
  double offset_prior_sigma_deg = 2.0;  ///< at the steering wheel
  double max_offset_deg = 5.0;          ///< the state is held within +-this
  double gain_prior_sigma = 0.1;        ///< relative: ratios of passenger cars differ by about 10 %
  double max_gain_error = 0.25;
  double understeer_prior_rad_per_mps2 = 0.005;  ///< the middle of 0.0035-0.007
  double understeer_prior_sigma_rad_per_mps2 = 0.0015;
  double min_understeer_rad_per_mps2 = 0.0;
  double max_understeer_rad_per_mps2 = 0.01;
  double constant_walk_per_sqrt_s = 1e-5;  ///< offset (deg), gain and K_us (x 1e-3) move this slowly
  /// White noise of the model's rate, learnt per drive between the bounds, plus a part proportional
  /// to the rate (slip, the ratio's non-linearity and the yaw's lag behind the wheels in turns).
  double noise_sigma_radps = 0.005;
  double min_noise_sigma_radps = 0.001;
  double max_noise_sigma_radps = 0.05;
  double relative_noise = 0.05;
};

/// The heading rate the model gives, rad/s clockwise, for `steering_deg` (+ = left) at `speed_mps`.
double steering_model_rate_radps(const HeadingState::Vector& x, double steering_deg, double speed_mps,
                                 const SteeringSourceOptions& options);

/// As a measurement of the state: observation 0, prediction = yaw rate - the model's rate, with its
/// Jacobian (the model's rate depends on the offset, gain and understeer states).
SourcePrediction predict_steering_residual_radps(const HeadingState::Vector& x, double steering_deg,
                                                 double speed_mps, const SteeringSourceOptions& options);

}  // namespace gnssguard
