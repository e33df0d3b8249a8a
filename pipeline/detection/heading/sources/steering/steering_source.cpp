// The steering model's measurement function.
#include "detection/heading/sources/steering/steering_source.hpp"

#include <cmath>
#include <numbers>

namespace gnssguard {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace

double steering_model_rate_radps(const HeadingState::Vector& x, double steering_deg, double speed_mps,
                                 const SteeringSourceOptions& options) {
  using S = HeadingState;
  const double road_wheel_rad = (steering_deg - x[S::steering_offset]) / options.steering_ratio * kRadPerDeg;
  const double length_m = options.wheelbase_m + x[S::understeer_gradient] * speed_mps * speed_mps;
  return -(1.0 + x[S::steering_gain]) * speed_mps * std::tan(road_wheel_rad) / length_m;
}

SourcePrediction predict_steering_residual_radps(const HeadingState::Vector& x, double steering_deg,
                                                 double speed_mps, const SteeringSourceOptions& options) {
  using S = HeadingState;
  const double road_wheel_rad = (steering_deg - x[S::steering_offset]) / options.steering_ratio * kRadPerDeg;
  const double tan_delta = std::tan(road_wheel_rad);
  const double v2 = speed_mps * speed_mps;
  const double length_m = options.wheelbase_m + x[S::understeer_gradient] * v2;
  const double gain = 1.0 + x[S::steering_gain];
  const double model = -gain * speed_mps * tan_delta / length_m;
  SourcePrediction p;
  p.value = x[S::yaw_rate] - model;
  p.jacobian[S::yaw_rate] = 1.0;
  // d(model)/d(offset) = gain v sec^2(delta) / (L ratio) per rad of offset at the wheel, per deg here.
  const double sec2 = 1.0 + tan_delta * tan_delta;
  p.jacobian[S::steering_offset] =
      -gain * speed_mps * sec2 * kRadPerDeg / (options.steering_ratio * length_m);
  p.jacobian[S::steering_gain] = speed_mps * tan_delta / length_m;
  p.jacobian[S::understeer_gradient] = -gain * speed_mps * tan_delta * v2 / (length_m * length_m);
  return p;
}

}  // namespace gnssguard
