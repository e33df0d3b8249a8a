// The heading-rate fusion's state (heading_fusion.hpp): the true heading rate and the constants
// of every source, with the indices each source's measurement function reads.
#pragma once

#include <Eigen/Core>

namespace gnssguard {

struct HeadingState {
  enum Index : int {
    yaw_rate = 0,             ///< true heading rate, rad/s clockwise from north
    gyro_bias,                ///< rad/s
    gyro_scale,               ///< relative: the gyro reads the rate x (1 + it)
    gyro_wobble,              ///< rad/s, first-order Gauss-Markov
    steering_offset,          ///< steering-wheel angle that drives straight, deg
    steering_gain,            ///< relative error of the nominal ratio's gain: rate x (1 + it)
    understeer_gradient,      ///< rad of road-wheel angle per m/s^2 of lateral acceleration
    wheel_radius_difference,  ///< (left - right rear rolling radius) / mean, dimensionless
    count
  };
  static constexpr int kStates = count;
  using Vector = Eigen::Matrix<double, kStates, 1>;
  using Matrix = Eigen::Matrix<double, kStates, kStates>;
};

/// A source's predicted observation and its Jacobian against the state (one row of H).
struct SourcePrediction {
  double value = 0.0;
  HeadingState::Vector jacobian = HeadingState::Vector::Zero();
};

}  // namespace gnssguard
