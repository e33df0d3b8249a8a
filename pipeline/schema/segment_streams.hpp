// The native-rate sensor streams of one comma2k19 segment, as ingest reads them from the .npy tree
// and stores them in ingest.h5. Value types only; reading the tree lives in ingest/segment_reader.hpp.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace gnssguard {

/// One stream: sample times on the device boot clock and one row of values per sample.
struct SensorStream {
  Eigen::VectorXd t_boot_s;
  Eigen::MatrixXd value;             ///< rows = samples
  std::vector<std::string> columns;  ///< names with units, one per column of `value`

  Eigen::Index size() const { return t_boot_s.size(); }
};

/// comma2k19's global_pose: the pose from comma's INS/GNSS/vision optimiser, the best truth there is.
struct GlobalPose {
  Eigen::VectorXd t_boot_s;           ///< frame_times
  Eigen::VectorXd gps_time_s;         ///< frame_gps_times as week x 604800 + time of week, s
  Eigen::MatrixXd position_ecef_m;    ///< N x 3
  Eigen::MatrixXd velocity_ecef_mps;  ///< N x 3
};

struct SegmentStreams {
  std::string source;          ///< the segment folder
  SensorStream gnss_ublox;     ///< lat_deg, lon_deg, speed_mps, utc_timestamp_ms, altitude_m, bearing_deg
  SensorStream can_speed;      ///< speed_mps
  SensorStream can_steering;   ///< steering_deg
  SensorStream accelerometer;  ///< accel_forward_mps2, accel_right_mps2, accel_down_mps2
  std::optional<SensorStream> gyro;  ///< gyro_forward_radps, gyro_right_radps, gyro_down_radps
  /// Four wheel speeds, m/s, in WheelSpeedColumn order (comma2k19's, the synthetic tree's and the CSV
  /// reader's): their mean is CAN speed, and in a turn the inner pair is the slower one.
  std::optional<SensorStream> wheel_speed;
  std::optional<GlobalPose> global_pose;
};

/// Column names of the u-blox stream, in the file's order.
const std::vector<std::string>& gnss_ublox_columns();
enum GnssColumn : Eigen::Index {
  kGnssLat = 0,
  kGnssLon = 1,
  kGnssSpeed = 2,
  kGnssUtcMs = 3,
  kGnssAltitude = 4,
  kGnssBearing = 5
};

/// Columns of the wheel_speed stream. Checked on the real comma minute: the mean of the four is CAN
/// speed, and the rear-left minus rear-right speed follows the gyro's clockwise yaw rate x 1.57 m
/// (1 s means, correlation 0.80), the front pair's less (steered wheels), a left-right pair across
/// the axles hardly (|correlation| below 0.25).
enum WheelSpeedColumn : Eigen::Index {
  kWheelFrontLeft = 0,
  kWheelFrontRight = 1,
  kWheelRearLeft = 2,
  kWheelRearRight = 3
};

}  // namespace gnssguard
