// Sensor models of the synthetic drives, set from measurements of the real comma2k19 segment
// (docs/synthetic-data.md): CAN speed, steering and wheel speeds, the IMU accelerometer and gyro,
// the u-blox GNSS fixes and the global_pose truth, in the dtypes, shapes, axes and signs of the
// real files.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/npy.hpp"
#include "synth/gauss_markov.hpp"
#include "synth/vehicle.hpp"

namespace gnssguard::synth {

/// Every number here was measured on the real segment (Example_1, segment 40) unless noted.
struct SensorParameters {
  // CAN: 82.9 Hz mean with broad spacing (0.2..26 ms); modelled as a 12.06 ms grid + U(+-5 ms).
  double can_period_s = 0.01206;
  double can_jitter_s = 0.005;
  double can_speed_scale = 0.9915;  ///< CAN/GNSS speed ratio (0.9915 real)
  double can_latency_s = 0.0;       ///< CAN messages report the state this long before their time
  std::array<double, 4> wheel_scale = {1.0011, 1.0011, 0.9991, 0.9987};  ///< FL FR RL RR / mean
  double wheel_speed_noise_mps = 0.058;
  double wheel_speed_quantum_mps = 0.01 / 3.6;   ///< 0.01 km/h; CAN speed is the mean of the four
  double half_track_m = 0.5 * kRearTrackWidthM;  ///< inner/outer wheel difference in turns (assumed)
  double steering_offset_deg = -0.18;  ///< at the steering wheel; each route draws its own around it
  double steering_noise_deg = 0.04;
  double steering_quantum_deg = 0.1;  ///< CAN's resolution (comma's and the BMW's: 0.1 deg)
  double steering_latency_s = 0.0;    ///< steering reports the angle this long before its time, after CAN's
  double steering_time_offset_s = -0.0055;  ///< steering message time minus speed message time
  double steering_time_jitter_s = 0.001;
  // IMU: 104.2 Hz, accelerometer and gyro share timestamps; FRD axes, specific force (gravity
  // reads -g on the down axis), yaw rate positive clockwise on the down axis.
  double imu_period_s = 0.0096;
  double imu_period_jitter_s = 0.00001;
  std::array<double, 3> accel_bias_mps2 = {-0.71, -0.13, 0.15};
  std::array<double, 3> accel_noise_mps2 = {0.57, 0.39, 0.51};  ///< engine and road vibration
  double accel_quantum_mps2 = 0.00238037109375;
  std::array<double, 3> gyro_bias_radps = {-7.2e-4, 4.5e-4, -4.4e-4};
  std::array<double, 3> gyro_noise_radps = {0.0089, 0.0189, 0.0029};
  double gyro_quantum_radps = 0.0012054443359375;
  /// 0: the gyro shares the accelerometer's samples (the comma device); else its own clock (a phone).
  double gyro_rate_hz = 0.0;
  /// The down-axis gyro reads the yaw rate x (gyro_scale + a Gauss-Markov variation of sd
  /// gyro_scale_sigma, tau gyro_scale_tau_s): a phone's rotation projected on a moving vertical.
  double gyro_scale = 1.0;
  double gyro_scale_sigma = 0.0;
  double gyro_scale_tau_s = 5.0;
  /// Plus a Gauss-Markov rate error (sd, tau): a dashboard mount's pitch and roll leaking into the
  /// measured vertical, which is what keeps a phone gyro's correlation with the course at 0.8-0.9.
  double gyro_wobble_radps = 0.0;
  double gyro_wobble_tau_s = 1.0;
  // u-blox: 10 Hz on the UTC grid, 3.3 % dropped epochs (19 of 578), never two in a row.
  double gnss_period_s = 0.1;  ///< whole milliseconds (utc_timestamp is in ms); profile key gnss_rate_hz
  double gnss_drop_probability = 0.0342;      ///< raw draw; 0.033 after the no-two-in-a-row rule
  double gnss_bias_horizontal_sigma_m = 1.5;  ///< per axis; about 2 m total as on the real segment
  double gnss_bias_vertical_sigma_m = 2.5;
  double gnss_bias_tau_s = 300.0;
  double gnss_bias_smoothing_s = 30.0;     ///< low-pass on the bias: smooth fix-to-fix changes (mm)
  double gnss_noise_horizontal_m = 0.010;  ///< white, per axis: sets the step error (~1 cm)
  double gnss_noise_vertical_m = 0.02;
  double gnss_speed_noise_mps = 0.06;
  double gnss_bearing_noise_deg = 0.1;
  int position_decimals = 7;           ///< lat/lon written rounded to 10^-decimals deg (u-blox 1e-7)
  double static_hold_speed_mps = 0.0;  ///< below this true speed the fix repeats the last one; 0 off
  double gnss_log_lag_s = 0.2024;      ///< log time t minus the fix's time (frame clock)
  double gnss_log_jitter_s = 0.009;
  double gnss_log_jitter_min_s = -0.015;
  double gnss_log_jitter_max_s = 0.015;
  // global_pose: 20 Hz frames.
  double pose_period_s = 0.05;
  double pose_jitter_s = 0.0001;
};

/// The true states over a time span on the uniform internal grid, with interpolation.
class TrajectoryWindow {
 public:
  explicit TrajectoryWindow(std::vector<TrueState> states);
  TrueState at(double t_s) const;
  double begin_s() const { return states_.front().t_s; }
  double end_s() const { return states_.back().t_s; }

 private:
  std::vector<TrueState> states_;
};

/// One stream as written: `t` (N,) and `value` with the real file's shape.
struct StreamArrays {
  NpyArray t;
  NpyArray value;
};

/// The arrays of one segment, keyed by their path under the segment folder
/// ("processed_log/CAN/speed", "global_pose/frame_times", ...).
struct SegmentArrays {
  std::map<std::string, StreamArrays> streams;
  std::map<std::string, NpyArray> global_pose;
};

/// The sample-time grids of one stream (persistent across segments so a drive is seamless).
struct StreamClock {
  double first_s = 0.0;
  double period_s = 0.0;
  std::uint64_t next_index = 0;
};

/// CAN and IMU models. Their clocks and random streams carry on from segment to segment.
class VehicleSensors {
 public:
  VehicleSensors(SensorParameters parameters, std::uint64_t seed, double start_time_s);
  /// Adds processed_log/CAN/{speed,steering_angle,wheel_speed} and IMU/{accelerometer,gyro} for
  /// samples with t in [t_begin_s, t_end_s).
  void generate(const TrajectoryWindow& truth, double t_begin_s, double t_end_s, SegmentArrays& out);

 private:
  void generate_can(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out);
  void generate_imu(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out);
  void generate_own_clock_gyro(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out);
  double gyro_down_rate(double yaw_rate_radps, double t_s);

  SensorParameters parameters_;
  RandomStream rng_;
  std::uint64_t timing_seed_;
  StreamClock can_clock_;
  StreamClock imu_clock_;
  StreamClock gyro_clock_;  ///< used when gyro_rate_hz > 0
  RandomStream gyro_rng_;   ///< own stream, so the other sensors' draws do not depend on the gyro
  GaussMarkov gyro_scale_variation_;
  GaussMarkov gyro_wobble_;
  double gyro_error_time_s_;
};

/// Rounds to a multiple of `quantum`.
double quantize(double value, double quantum);
/// The value a float32 would hold (the real u-blox speed and bearing are float32).
double round_to_float32(double value);

}  // namespace gnssguard::synth
