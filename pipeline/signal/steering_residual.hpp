// How well CAN steering explains a heading-rate sensor: the linear bicycle model yaw rate = a x speed
// x steering + b (yaw rate = v tan(delta / ratio) / L, small angles; Rajamani, Vehicle Dynamics and
// Control, 2012, section 2.2), fitted by least squares, with its correlation and residual, raw and
// after a moving average. One statistic for the real drives, the synthetic ones calibrated against
// them (docs/synthetic-data.md, "Steering"), and a monitor that fuses steering with the gyro.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace gnssguard {

/// One segment's samples on the heading-rate sensor's clock, CAN speed and steering interpolated there.
struct SteeringYawSamples {
  Eigen::VectorXd t_s;             ///< the heading-rate sensor's times, increasing
  Eigen::VectorXd yaw_rate_radps;  ///< counter-clockwise positive (minus comma's gyro down axis)
  Eigen::VectorXd speed_mps;       ///< CAN speed
  Eigen::VectorXd steering_deg;    ///< steering-wheel angle, left positive
};

/// The heading-rate samples with speed and steering interpolated at their times; samples outside
/// either CAN stream are left out. Every stream's t must be strictly increasing.
SteeringYawSamples steering_yaw_samples(const Eigen::VectorXd& t_yaw_s, const Eigen::VectorXd& yaw_rate_radps,
                                        const Eigen::VectorXd& t_speed_s, const Eigen::VectorXd& speed_mps,
                                        const Eigen::VectorXd& t_steering_s,
                                        const Eigen::VectorXd& steering_deg);

struct SteeringResidualOptions {
  double min_speed_mps = 3.0;  ///< samples below it are left out: a crawling car's yaw says nothing
  /// The smoothed residual's centred moving average (of yaw rate and speed x steering, within a
  /// segment), s: white sensor noise averages out, the model's errors (understeer, latency) do not.
  double smoothing_window_s = 1.0;
};

struct SteeringResidual {
  std::size_t samples = 0;                   ///< moving samples the fit used
  double slope_radps_per_mps_deg = 0.0;      ///< a: pi / 180 / (ratio x wheelbase) for a kinematic car
  double offset_radps = 0.0;                 ///< b: the sensor's bias plus what a steering offset leaves
  double correlation = 0.0;                  ///< of yaw rate with speed x steering
  double residual_rms_radps = 0.0;           ///< rms of yaw rate - (a x speed x steering + b)
  std::size_t smoothed_samples = 0;          ///< moving samples whose whole window lies in their segment
  double smoothed_residual_rms_radps = 0.0;  ///< the same residual, both sides smoothed, the same fit
};

/// The fit over all segments' moving samples together. Throws DataError when fewer than 10 moving
/// samples exist or speed x steering does not vary (a drive that never steers fits no slope).
SteeringResidual fit_steering_residual(const std::vector<SteeringYawSamples>& segments,
                                       const SteeringResidualOptions& options = {});

}  // namespace gnssguard
