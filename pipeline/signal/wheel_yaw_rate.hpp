// The heading rate of the rear axle's wheel speeds: a rigid car whose rear wheels roll without slip
// and are not steered turns at (left - right) / track width, whatever its speed or steering. No
// GNSS signal touches it; its noise is the wheel speeds' over the track (about 0.05 rad/s per
// sample on comma2k19's car, docs/noise-models.md "Rear wheel speeds").
#pragma once

#include <Eigen/Core>

#include "core/vehicle_geometry.hpp"

namespace gnssguard {

/// Yaw rate, rad/s, clockwise positive (the project's heading rate, as the gyro's down axis): the
/// left wheel faster than the right is a right turn. Speeds in m/s; a NaN speed gives NaN.
inline double rear_wheel_yaw_rate_radps(double left_mps, double right_mps,
                                        double track_width_m = kRearTrackWidthM) {
  return (left_mps - right_mps) / track_width_m;
}

/// The same at every fix. Throws DataError when the two differ in length and NumericError for a
/// track width that is not positive.
Eigen::VectorXd rear_wheel_yaw_rate_radps(const Eigen::VectorXd& left_mps, const Eigen::VectorXd& right_mps,
                                          double track_width_m = kRearTrackWidthM);

}  // namespace gnssguard
