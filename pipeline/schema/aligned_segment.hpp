// One segment's sensor data aligned at each u-blox fix: the value type that align writes and that
// label, attack-inject and detect read. Column i of every vector belongs to fix i.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace gnssguard {

struct AlignedSegment {
  std::string source;  ///< the segment folder it came from (as ingest recorded it)

  Eigen::VectorXd t_boot_s;  ///< fix time on the device boot clock (the CAN/IMU clock), s
  Eigen::VectorXd t_utc_s;   ///< fix time from utc_timestamp, s since the Unix epoch
  Eigen::VectorXd dt_s;      ///< t_utc_s[i+1] - t_utc_s[i]; NaN for the last fix
  Eigen::VectorXd lat_deg;
  Eigen::VectorXd lon_deg;
  Eigen::VectorXd gnss_speed_mps;
  Eigen::VectorXd bearing_deg;  ///< u-blox course over ground, degrees clockwise from north
  Eigen::VectorXd can_speed_mps;
  Eigen::VectorXd steering_deg;
  Eigen::VectorXd accel_forward_mps2;
  Eigen::VectorXd accel_right_mps2;
  Eigen::VectorXd accel_down_mps2;
  /// Gyro rates about the IMU's forward, right and down axes, rad/s; empty when the segment has no gyro.
  Eigen::VectorXd gyro_forward_radps;
  Eigen::VectorXd gyro_right_radps;
  Eigen::VectorXd gyro_down_radps;
  /// 1 where the step from fix i to i+1 is longer than gap_factor x nominal (a dropped epoch); 0 for the last
  /// fix.
  std::vector<std::uint8_t> gap;
  /// CAN rear wheel speeds at each fix, m/s; empty when the segment logs no wheel speeds. Their
  /// difference over the track width is a heading rate that no GNSS signal touches.
  Eigen::VectorXd wheel_speed_rear_left_mps;
  Eigen::VectorXd wheel_speed_rear_right_mps;

  Eigen::Index fix_count() const { return t_boot_s.size(); }
  bool has_gyro() const { return gyro_down_radps.size() == t_boot_s.size() && t_boot_s.size() > 0; }
  bool has_rear_wheel_speeds() const {
    return t_boot_s.size() > 0 && wheel_speed_rear_left_mps.size() == t_boot_s.size() &&
           wheel_speed_rear_right_mps.size() == t_boot_s.size();
  }
};

}  // namespace gnssguard
