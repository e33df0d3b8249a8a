// Mounting rotations: from angles, and estimated from gravity and the car's acceleration.
#include "ingest/csv/imu_mounting.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace gnssguard {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace

CarFromDevice car_from_device_rpy(double roll_deg, double pitch_deg, double yaw_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kRadPerDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

MountingEstimate estimate_mounting(const Eigen::MatrixXd& accel_device_mps2, const Eigen::VectorXd& speed_mps,
                                   const Eigen::VectorXd& forward_accel_mps2,
                                   const MountingEstimateSettings& settings, const std::string& file) {
  MountingEstimate estimate;
  Eigen::Vector3d standing_sum = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < accel_device_mps2.rows(); ++i) {
    if (std::isfinite(speed_mps[i]) && speed_mps[i] < settings.standing_speed_mps) {
      standing_sum += accel_device_mps2.row(i).transpose();
      ++estimate.standing_samples;
    }
  }
  if (estimate.standing_samples < settings.min_samples) {
    throw DataError(
        file, "mounting",
        fmt::format("cannot estimate the mounting: {} samples standing (speed < {} m/s), "
                    "need {}; give mounting_rpy_deg or mounting_matrix",
                    estimate.standing_samples, settings.standing_speed_mps, settings.min_samples));
  }
  const Eigen::Vector3d mean_standing = standing_sum / static_cast<double>(estimate.standing_samples);
  estimate.gravity_mps2 = mean_standing.norm();
  const Eigen::Vector3d down = -mean_standing.normalized();  // specific force points up while standing

  // Horizontal specific force is the car's acceleration: forward x dv/dt plus the turn's lateral part,
  // which does not correlate with dv/dt and so averages out of the fit.
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < accel_device_mps2.rows(); ++i) {
    if (std::isfinite(speed_mps[i]) && std::isfinite(forward_accel_mps2[i]) &&
        speed_mps[i] >= settings.standing_speed_mps &&
        std::abs(forward_accel_mps2[i]) >= settings.min_forward_accel_mps2) {
      const Eigen::Vector3d f = accel_device_mps2.row(i).transpose();
      weighted += forward_accel_mps2[i] * (f - f.dot(down) * down);
      ++estimate.accelerating_samples;
    }
  }
  if (estimate.accelerating_samples < settings.min_samples || weighted.norm() == 0.0) {
    throw DataError(
        file, "mounting",
        fmt::format("cannot estimate the mounting: {} samples speeding up or braking "
                    "(|dv/dt| >= {} m/s^2), need {}; give mounting_rpy_deg or mounting_matrix",
                    estimate.accelerating_samples, settings.min_forward_accel_mps2, settings.min_samples));
  }
  const Eigen::Vector3d forward = (weighted - weighted.dot(down) * down).normalized();
  const Eigen::Vector3d right = down.cross(forward);
  estimate.car_from_device.row(0) = forward.transpose();
  estimate.car_from_device.row(1) = right.transpose();
  estimate.car_from_device.row(2) = down.transpose();
  return estimate;
}

double rotation_angle_between_deg(const CarFromDevice& a, const CarFromDevice& b) {
  const double cosine = std::clamp(((a * b.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cosine) / kRadPerDeg;
}

}  // namespace gnssguard
