// The rotation from a phone's (or any IMU's) axes to the car's forward/right/down axes: given as
// roll, pitch, yaw or a matrix, or estimated from the drive itself, from gravity while the car
// stands and from the forward acceleration while it speeds up and brakes.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace gnssguard {

/// R with car = R x device; rows are the car's forward, right and down axes in device coordinates.
using CarFromDevice = Eigen::Matrix3d;

/// The rotation of a device turned by yaw about down, then pitch about right, then roll about
/// forward (aerospace z-y-x order) relative to the car: car = Rz(yaw) Ry(pitch) Rx(roll) device.
CarFromDevice car_from_device_rpy(double roll_deg, double pitch_deg, double yaw_deg);

/// What the estimate saw: enough to judge it (and to log it).
struct MountingEstimate {
  CarFromDevice car_from_device = CarFromDevice::Identity();
  std::size_t standing_samples = 0;      ///< samples the gravity direction was averaged over
  std::size_t accelerating_samples = 0;  ///< samples the forward direction was fitted on
  double gravity_mps2 = 0.0;             ///< |mean specific force| while standing (about 9.8)
};

struct MountingEstimateSettings {
  double standing_speed_mps = 0.3;      ///< slower than this: standing (gravity only)
  double min_forward_accel_mps2 = 0.5;  ///< |dv/dt| at least this: speeding up or braking
  std::size_t min_samples = 20;         ///< fewer standing or accelerating samples: DataError
};

/// Estimates the mounting from specific force in device axes (`accel_device_mps2`, rows = samples,
/// m/s^2, as an accelerometer measures it: +g upward while standing) and the car's speed and its
/// rate of change at the same samples (NaN where unknown: such samples are left out). Down is minus the mean
/// standing specific force; forward is the least-squares direction of the horizontal specific force against
/// dv/dt; right completes the right-handed frame. `file` names the data in errors (too few samples:
/// DataError).
MountingEstimate estimate_mounting(const Eigen::MatrixXd& accel_device_mps2, const Eigen::VectorXd& speed_mps,
                                   const Eigen::VectorXd& forward_accel_mps2,
                                   const MountingEstimateSettings& settings, const std::string& file);

/// The angle of the rotation that takes `a` to `b`, degrees (a test's and a log's measure of error).
double rotation_angle_between_deg(const CarFromDevice& a, const CarFromDevice& b);

}  // namespace gnssguard
