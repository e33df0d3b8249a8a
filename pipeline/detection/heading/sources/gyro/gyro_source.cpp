// The gyro's measurement function.
#include "detection/heading/sources/gyro/gyro_source.hpp"

namespace gnssguard {

SourcePrediction predict_gyro_radps(const HeadingState::Vector& x) {
  using S = HeadingState;
  SourcePrediction p;
  p.value = (1.0 + x[S::gyro_scale]) * x[S::yaw_rate] + x[S::gyro_bias] + x[S::gyro_wobble];
  p.jacobian[S::yaw_rate] = 1.0 + x[S::gyro_scale];
  p.jacobian[S::gyro_scale] = x[S::yaw_rate];
  p.jacobian[S::gyro_bias] = 1.0;
  p.jacobian[S::gyro_wobble] = 1.0;
  return p;
}

}  // namespace gnssguard
