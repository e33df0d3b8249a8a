// Statistics of one comma2k19-shaped segment, measured the same way on real and synthetic data, so
// the synthetic models can be calibrated against the real segment and their differences stated.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "signal/steering_residual.hpp"

namespace gnssguard::synth {

/// Sample-time statistics of one stream's `t`.
struct StreamTiming {
  std::size_t samples = 0;
  double rate_hz = 0.0;  ///< (samples - 1) / (t_last - t_first)
  double dt_min_s = 0.0;
  double dt_median_s = 0.0;
  double dt_max_s = 0.0;
  double dt_std_s = 0.0;
};

struct ErrorSummary {
  double mean = 0.0;  ///< signed mean
  double abs_mean = 0.0;
  double p99 = 0.0;  ///< of the absolute value
  double max = 0.0;  ///< of the absolute value
};

struct SegmentStatistics {
  StreamTiming gnss, can_speed, steering, accelerometer, gyro, pose;
  double dropped_epoch_fraction = 0.0;  ///< utc steps of 200 ms or more / all steps
  double gnss_log_lag_mean_s = 0.0;     ///< log t minus the fix time on the frame clock
  double gnss_log_lag_std_s = 0.0;
  /// |GNSS step| - |truth step|, truth interpolated at the fix's UTC time via frame_gps_times.
  ErrorSummary step_error_utc_m;
  /// The same with truth interpolated at the log time t on frame_times (worse: t jitters).
  ErrorSummary step_error_log_time_m;
  ErrorSummary horizontal_error_m;  ///< |fix - truth| at the fix's UTC time
  double gnss_speed_min_mps = 0.0, gnss_speed_max_mps = 0.0;
  double gnss_step_min_m = 0.0, gnss_step_max_m = 0.0;
  double can_gnss_speed_ratio = 0.0;  ///< least squares CAN / GNSS speed at fixes above 2 m/s
  double can_speed_noise_mps = 0.0;   ///< std of CAN speed minus its 21-sample moving mean
  double steering_noise_deg = 0.0;    ///< the same for the steering angle
  std::vector<double> accel_mean_mps2, accel_noise_mps2;  ///< forward, right, down
  std::vector<double> gyro_mean_radps, gyro_noise_radps;
  double yaw_rate_gyro_correlation = 0.0;  ///< corr(-gyro down, truth yaw rate ccw), 1 s averages, moving
};

/// Reads the segment's u-blox, CAN, IMU and global_pose files. Throws DataError naming a missing or
/// malformed file.
SegmentStatistics measure_segment_statistics(const std::filesystem::path& segment_dir);

/// The segment's gyro down axis (sign flipped: counter-clockwise) with CAN speed and steering at its
/// times, for fit_steering_residual. Throws DataError naming a missing or malformed file.
SteeringYawSamples read_steering_yaw_samples(const std::filesystem::path& segment_dir);

/// A Markdown table of the statistics, one column per segment (e.g. real and synthetic).
std::string format_statistics_table(const std::vector<std::string>& names,
                                    const std::vector<SegmentStatistics>& statistics);

}  // namespace gnssguard::synth
