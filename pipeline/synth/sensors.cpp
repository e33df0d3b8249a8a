// CAN and IMU sensor models of the synthetic drives (parameters measured on the real segment).
#include "synth/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gnssguard::synth {
namespace {

constexpr double kGravityMps2 = 9.80665;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::uint64_t kCanTimingStream = 201;
constexpr std::uint64_t kSteeringTimingStream = 202;
constexpr std::uint64_t kImuTimingStream = 203;
constexpr std::uint64_t kGyroTimingStream = 204;
constexpr double kGyroJitterFraction = 0.02;  // a phone's sensor clock: +-2 % of the period per sample

NpyArray column_vector(std::vector<double> values) {
  const std::size_t rows = values.size();
  return make_npy_float64(std::move(values), {rows});
}

NpyArray matrix(std::vector<double> values, std::size_t cols) {
  const std::size_t rows = values.size() / cols;
  return make_npy_float64(std::move(values), {rows, cols});
}

}  // namespace

double quantize(double value, double quantum) { return std::round(value / quantum) * quantum; }

double round_to_float32(double value) { return static_cast<double>(static_cast<float>(value)); }

TrajectoryWindow::TrajectoryWindow(std::vector<TrueState> states) : states_(std::move(states)) {}

TrueState TrajectoryWindow::at(double t_s) const {
  auto after = std::lower_bound(states_.begin(), states_.end(), t_s,
                                [](const TrueState& state, double t) { return state.t_s < t; });
  if (after == states_.begin()) return states_.front();
  if (after == states_.end()) return states_.back();
  return interpolate_state(*(after - 1), *after, t_s);
}

VehicleSensors::VehicleSensors(SensorParameters parameters, std::uint64_t seed, double start_time_s)
    : parameters_(parameters),
      rng_(seed, 301),
      timing_seed_(mix_seed(seed, 302)),
      can_clock_{start_time_s, parameters.can_period_s, 0},
      imu_clock_{start_time_s, parameters.imu_period_s, 0},
      gyro_clock_{start_time_s, parameters.gyro_rate_hz > 0.0 ? 1.0 / parameters.gyro_rate_hz : 0.0, 0},
      gyro_rng_(seed, 303),
      gyro_scale_variation_(parameters.gyro_scale_sigma, parameters.gyro_scale_tau_s, gyro_rng_),
      gyro_wobble_(parameters.gyro_wobble_radps, parameters.gyro_wobble_tau_s, gyro_rng_),
      gyro_error_time_s_(start_time_s) {}

// The down-axis reading (before bias, noise and quantum) of a counter-clockwise yaw rate at t_s.
// Without scale variation and wobble no random draw is made, so the comma gyro is unchanged.
double VehicleSensors::gyro_down_rate(double yaw_rate_radps, double t_s) {
  const SensorParameters& p = parameters_;
  if (p.gyro_scale_sigma <= 0.0 && p.gyro_wobble_radps <= 0.0) return -yaw_rate_radps * p.gyro_scale;
  const double dt_s = std::max(0.0, t_s - gyro_error_time_s_);
  gyro_error_time_s_ = std::max(gyro_error_time_s_, t_s);
  const double scale = p.gyro_scale + gyro_scale_variation_.step(dt_s, gyro_rng_);
  return -yaw_rate_radps * scale + gyro_wobble_.step(dt_s, gyro_rng_);
}

void VehicleSensors::generate(const TrajectoryWindow& truth, double /*t_begin_s*/, double t_end_s,
                              SegmentArrays& out) {
  // Clocks carry on from the previous segment, so every sample before t_end not yet written belongs here.
  generate_can(truth, t_end_s, out);
  generate_imu(truth, t_end_s, out);
  if (parameters_.gyro_rate_hz > 0.0) generate_own_clock_gyro(truth, t_end_s, out);
}

void VehicleSensors::generate_can(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out) {
  const SensorParameters& p = parameters_;
  const std::uint64_t timing_seed = timing_seed_;
  std::vector<double> t_speed, speed, t_steer, steer, wheels;
  for (;; ++can_clock_.next_index) {
    const std::uint64_t n = can_clock_.next_index;
    const double jitter = (2.0 * indexed_uniform(timing_seed, kCanTimingStream, n) - 1.0) * p.can_jitter_s;
    const double t = can_clock_.first_s + static_cast<double>(n) * p.can_period_s + jitter;
    if (t >= t_end_s) break;
    const TrueState state = truth.at(t - p.can_latency_s);
    const double turn_mps = p.half_track_m * state.yaw_rate_radps;  // left wheels slower in a left turn
    const std::array<double, 4> side = {-1.0, 1.0, -1.0, 1.0};
    double sum = 0.0;
    for (std::size_t w = 0; w < 4; ++w) {
      const double wheel = state.speed_mps * p.can_speed_scale * p.wheel_scale[w] + side[w] * turn_mps +
                           p.wheel_speed_noise_mps * rng_.normal();
      const double reading =
          state.speed_mps > 0.0 ? quantize(std::max(0.0, wheel), p.wheel_speed_quantum_mps) : 0.0;
      wheels.push_back(reading);
      sum += reading;
    }
    t_speed.push_back(t);
    speed.push_back(0.25 * sum);
    const double steer_jitter =
        (2.0 * indexed_uniform(timing_seed, kSteeringTimingStream, n) - 1.0) * p.steering_time_jitter_s;
    t_steer.push_back(t + p.steering_time_offset_s + steer_jitter);
    const TrueState steer_state = truth.at(t_steer.back() - p.can_latency_s - p.steering_latency_s);
    const double wheel_deg = steer_state.steering_wheel_angle_rad * kRadToDeg;
    steer.push_back(quantize(wheel_deg + p.steering_offset_deg + p.steering_noise_deg * rng_.normal(),
                             p.steering_quantum_deg));
  }
  std::vector<double> t_wheels = t_speed;
  out.streams["processed_log/CAN/speed"] = {column_vector(t_speed), matrix(speed, 1)};
  out.streams["processed_log/CAN/wheel_speed"] = {column_vector(std::move(t_wheels)),
                                                  matrix(std::move(wheels), 4)};
  out.streams["processed_log/CAN/steering_angle"] = {column_vector(std::move(t_steer)),
                                                     column_vector(std::move(steer))};
}

void VehicleSensors::generate_imu(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out) {
  const SensorParameters& p = parameters_;
  const std::uint64_t timing_seed = timing_seed_;
  const bool gyro_with_accel = p.gyro_rate_hz <= 0.0;
  std::vector<double> t_imu, accel, gyro;
  for (;; ++imu_clock_.next_index) {
    const std::uint64_t n = imu_clock_.next_index;
    const double jitter =
        (2.0 * indexed_uniform(timing_seed, kImuTimingStream, n) - 1.0) * p.imu_period_jitter_s;
    const double t = imu_clock_.first_s + static_cast<double>(n) * p.imu_period_s + jitter;
    if (t >= t_end_s) break;
    const TrueState s = truth.at(t);
    // Specific force in forward-right-down axes: f = a - g; gravity reads -g cos(pitch) on "down".
    const std::array<double, 3> force = {s.accel_forward_mps2 + kGravityMps2 * std::sin(s.pitch_rad),
                                         -s.speed_mps * s.yaw_rate_radps,
                                         -kGravityMps2 * std::cos(s.pitch_rad)};
    const std::array<double, 3> rate = {0.0, 0.0,
                                        gyro_with_accel ? gyro_down_rate(s.yaw_rate_radps, t) : 0.0};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      accel.push_back(
          quantize(force[axis] + p.accel_bias_mps2[axis] + p.accel_noise_mps2[axis] * rng_.normal(),
                   p.accel_quantum_mps2));
      if (gyro_with_accel)
        gyro.push_back(
            quantize(rate[axis] + p.gyro_bias_radps[axis] + p.gyro_noise_radps[axis] * rng_.normal(),
                     p.gyro_quantum_radps));
    }
    t_imu.push_back(t);
  }
  out.streams["processed_log/IMU/accelerometer"] = {column_vector(t_imu), matrix(std::move(accel), 3)};
  if (gyro_with_accel)
    out.streams["processed_log/IMU/gyro"] = {column_vector(std::move(t_imu)), matrix(std::move(gyro), 3)};
}

// A gyro on its own clock (a phone's), with its own random stream; same axes, biases and quanta.
void VehicleSensors::generate_own_clock_gyro(const TrajectoryWindow& truth, double t_end_s,
                                             SegmentArrays& out) {
  const SensorParameters& p = parameters_;
  std::vector<double> t_gyro, gyro;
  for (;; ++gyro_clock_.next_index) {
    const std::uint64_t n = gyro_clock_.next_index;
    const double jitter = (2.0 * indexed_uniform(timing_seed_, kGyroTimingStream, n) - 1.0) *
                          kGyroJitterFraction * gyro_clock_.period_s;
    const double t = gyro_clock_.first_s + static_cast<double>(n) * gyro_clock_.period_s + jitter;
    if (t >= t_end_s) break;
    const TrueState s = truth.at(t);
    const std::array<double, 3> rate = {0.0, 0.0, gyro_down_rate(s.yaw_rate_radps, t)};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      gyro.push_back(
          quantize(rate[axis] + p.gyro_bias_radps[axis] + p.gyro_noise_radps[axis] * gyro_rng_.normal(),
                   p.gyro_quantum_radps));
    }
    t_gyro.push_back(t);
  }
  out.streams["processed_log/IMU/gyro"] = {column_vector(std::move(t_gyro)), matrix(std::move(gyro), 3)};
}

}  // namespace gnssguard::synth
