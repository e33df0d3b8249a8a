// The rear wheels' measurement function.
#include "detection/heading/sources/wheel_speed/wheel_speed_source.hpp"

namespace gnssguard {

double wheel_speed_rate_radps(double rear_left_mps, double rear_right_mps, const WheelSpeedSourceOptions& o) {
  return (rear_left_mps - rear_right_mps) / o.track_width_m;
}

SourcePrediction predict_wheel_speed_rate_radps(const HeadingState::Vector& x, double speed_mps,
                                                const WheelSpeedSourceOptions& options) {
  using S = HeadingState;
  SourcePrediction p;
  p.value = x[S::yaw_rate] + x[S::wheel_radius_difference] * speed_mps / options.track_width_m;
  p.jacobian[S::yaw_rate] = 1.0;
  p.jacobian[S::wheel_radius_difference] = speed_mps / options.track_width_m;
  return p;
}

}  // namespace gnssguard
