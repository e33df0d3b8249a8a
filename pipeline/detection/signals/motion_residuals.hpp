// The residuals of the motion detectors (detectors/motion/), which check the *direction* of GNSS
// motion against the vehicle's own sensors over a short window (about 1 s): the GNSS displacement vector
// against the one dead-reckoned from CAN speed and yaw rate, and the GNSS course change against the
// integrated yaw. A spoofer that keeps the true step length (which the paper's step-distance detector cannot
// see) must still turn the track, and the gyro says it did not. Yaw rate: IMU down-axis gyro (clockwise
// heading rate on comma2k19, checked on the real segment), or a kinematic bicycle model from the steering
// angle (Rajamani, "Vehicle Dynamics and Control", 2012, section 2.2) when there is no gyro, or every
// source fused (detection/heading/heading_fusion.hpp).
#pragma once

#include <array>
#include <string_view>
#include <utility>

#include "core/vehicle_geometry.hpp"
#include "detection/heading/heading_fusion.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/noise_model.hpp"

namespace gnssguard {

/// Bicycle model: heading rate (clockwise) = -gain x v x tan((steer - offset) / ratio) / wheelbase,
/// steering positive to the left as comma2k19 logs it.
struct SteeringModel {
  double steering_ratio = kSteeringRatio;  ///< steering-wheel angle / road-wheel angle
  double wheelbase_m = kWheelbaseM;
  double offset_deg = 0.0;  ///< steering wheel angle that drives straight
  double gain = 1.0;        ///< fitted correction (tyre slip, understeer); 1 = pure kinematics
};

/// Where the heading rate comes from: the gyro (the steering model where the drive has none), the
/// steering model, or every source the drive has fused (gyro, steering, rear wheel speeds).
enum class HeadingSource { gyro, steering, fused };
inline constexpr std::array<std::pair<std::string_view, HeadingSource>, 3> kHeadingSourceNames{
    {{"gyro", HeadingSource::gyro}, {"steering", HeadingSource::steering}, {"fused", HeadingSource::fused}}};

struct MotionOptions {
  double window_s = 1.0;           ///< the window over which displacement and course change are compared
  double course_baseline_s = 0.3;  ///< the GNSS course at fix k is the bearing from the fix this long before
  double min_speed_mps = 3.0;      ///< below it the GNSS course is too noisy to use
  double gyro_bias_radps = 0.0;    ///< subtracted from the gyro (estimate_gyro_bias_radps)
  double speed_scale = 1.0;        ///< CAN speed x scale = true speed (fit_speed_scale)
  HeadingSource heading_source = HeadingSource::gyro;
  SteeringModel steering;               ///< the steering source's model
  HeadingFusionOptions heading_fusion;  ///< the fused source's filter
  NoiseModel noise;                     ///< divides the residuals (fit_noise_model on the training split)
};

/// Heading rate clockwise from north, rad/s, per fix, from the gyro (minus bias), the steering
/// model, or the fusion of every source (which estimates the gyro's bias itself).
Eigen::VectorXd heading_rate_radps(const DetectorInput& input, const MotionOptions& options);

/// GNSS displacement over the window ending at each fix minus the dead-reckoned one, split along
/// and across the GNSS course at the window start (the dead reckoning is aligned with it), with
/// what its noise depends on. Where that course is undefined (the fixes barely move) along = the
/// difference of the two displacement lengths (its smallest value over every alignment) and
/// cross = 0. NaN for the first window_s. Dropped epochs need no special case: dead reckoning
/// integrates over their true dt.
struct DisplacementResiduals {
  Eigen::VectorXd along_m, cross_m;
  Eigen::VectorXd distance_m;         ///< dead-reckoned distance over the window
  Eigen::VectorXd turn_rad;           ///< integrated heading rate over the window
  Eigen::VectorXd speed_change_mps;   ///< CAN speed at the window's end minus at its start
  std::vector<std::uint8_t> aligned;  ///< 1 where the start course existed
};
DisplacementResiduals displacement_residuals(const DetectorInput& input, const MotionOptions& options);

/// GNSS course change over the window minus the integrated heading rate, with what its noise
/// depends on; NaN where either course is undefined (slow or standing: no course exists).
struct HeadingResiduals {
  Eigen::VectorXd residual_rad;
  Eigen::VectorXd turn_rad;         ///< integrated heading rate between the two courses
  Eigen::VectorXd start_speed_mps;  ///< GNSS speed over each course's baseline
  Eigen::VectorXd end_speed_mps;
};
HeadingResiduals heading_residuals(const DetectorInput& input, const MotionOptions& options);

/// Gyro bias over a trusted stretch of fixes [first, last]: (integrated gyro - GNSS course change) / time.
double estimate_gyro_bias_radps(const DetectorInput& input, const MotionOptions& options, Eigen::Index first,
                                Eigen::Index last);

/// CAN speed scale over a trusted stretch: sum of GNSS steps / sum of CAN speed x dt (DESIGN: CAN
/// reads about 0.9% low on the real segment).
double fit_speed_scale(const DetectorInput& input, Eigen::Index first, Eigen::Index last);

}  // namespace gnssguard
