// A small synthetic drive for the heading-fusion tests: a passenger car at 10 Hz that stands, pulls
// away and turns (true heading rate known), with a phone gyro (scale, bias, Gauss-Markov wobble),
// CAN steering through the bicycle model with understeer (offset, a ratio off nominal) and rear
// wheel speeds (tyre radii apart, white noise), in the project's clockwise convention.
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include "core/vehicle_geometry.hpp"
#include "detection/signals/detector_io.hpp"

namespace gnssguard::testing {

struct HeadingDriveOptions {
  double duration_s = 240.0;
  double gyro_scale = 1.1;
  double gyro_bias_radps = 0.002;
  double gyro_wobble_radps = 0.045;  ///< a phone's, 1 s correlation
  double gyro_white_radps = 0.003;
  double steering_offset_deg = 1.5;
  double steering_ratio = 1.05 * kSteeringRatio;
  double understeer_rad_per_mps2 = 0.004;
  double steering_noise_deg = 0.04;
  double wheel_noise_mps = 0.04;
  double wheel_radius_difference = 0.0005;  ///< left reads this much more per unit speed
  double track_width_m = 1.6;
  bool with_gyro = true, with_wheels = true;
  std::uint64_t seed = 7;
};

/// Clockwise heading rate: turns left and right of 0.3 rad/s peak every 20 s, straight between.
inline double heading_drive_rate_radps(double t_s) {
  const double phase = std::fmod(t_s, 40.0);
  if (phase < 5.0) return 0.0;
  const double sign = std::fmod(t_s, 80.0) < 40.0 ? 1.0 : -1.0;
  return phase < 15.0 ? sign * 0.3 * std::pow(std::sin(std::numbers::pi * (phase - 5.0) / 10.0), 2) : 0.0;
}
/// Standing for the first 10 s, then 8 to 14 m/s.
inline double heading_drive_speed_mps(double t_s) {
  return t_s < 10.0 ? 0.0 : std::min(1.0, (t_s - 10.0) / 5.0) * (11.0 + 3.0 * std::sin(0.05 * t_s));
}

struct HeadingDrive {
  DetectorInput input;
  Eigen::VectorXd true_rate_radps;
};

inline HeadingDrive heading_drive(const HeadingDriveOptions& o = {}) {
  constexpr double kDt = 0.1;
  std::mt19937_64 engine(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto n = static_cast<Eigen::Index>(std::lround(o.duration_s / kDt)) + 1;
  HeadingDrive d;
  DetectorInput& in = d.input;
  for (Eigen::VectorXd* v :
       {&in.t_boot_s, &in.dt_s, &in.lat_deg, &in.lon_deg, &in.can_speed_mps, &in.gyro_down_radps,
        &in.steering_deg, &in.wheel_speed_rear_left_mps, &in.wheel_speed_rear_right_mps, &d.true_rate_radps})
    v->setZero(n);
  in.gap.assign(static_cast<std::size_t>(n), 0);
  const double decay = std::exp(-kDt / 1.0);
  double wobble = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt, v = heading_drive_speed_mps(t);
    const double r = v > 0 ? heading_drive_rate_radps(t) : 0.0;
    d.true_rate_radps[i] = r;
    in.t_boot_s[i] = t;
    in.dt_s[i] = i + 1 < n ? kDt : NAN;
    in.lat_deg[i] = 37.4 + 1e-5 * static_cast<double>(i);
    in.lon_deg[i] = -122.1;
    in.can_speed_mps[i] = v;
    in.gyro_down_radps[i] =
        o.gyro_scale * r + o.gyro_bias_radps + wobble + o.gyro_white_radps * normal(engine);
    wobble = decay * wobble + o.gyro_wobble_radps * std::sqrt(1.0 - decay * decay) * normal(engine);
    // Bicycle model with understeer, inverted: road-wheel angle for the rate; + steering = left.
    const double road_wheel_rad =
        v > 0 ? std::atan(-r * (kWheelbaseM + o.understeer_rad_per_mps2 * v * v) / v) : 0.0;
    in.steering_deg[i] = road_wheel_rad * o.steering_ratio * 180.0 / std::numbers::pi +
                         o.steering_offset_deg + o.steering_noise_deg * normal(engine);
    const double half = 0.5 * o.track_width_m * r;  // clockwise: the left wheel is the outer one
    in.wheel_speed_rear_left_mps[i] =
        v > 0 ? v * (1.0 + 0.5 * o.wheel_radius_difference) + half + o.wheel_noise_mps * normal(engine) : 0.0;
    in.wheel_speed_rear_right_mps[i] =
        v > 0 ? v * (1.0 - 0.5 * o.wheel_radius_difference) - half + o.wheel_noise_mps * normal(engine) : 0.0;
  }
  if (!o.with_gyro) in.gyro_down_radps.resize(0);
  if (!o.with_wheels) in.wheel_speed_rear_left_mps.resize(0), in.wheel_speed_rear_right_mps.resize(0);
  in.gnss_step_m = gnss_step_distances_m(in.lat_deg, in.lon_deg);
  return d;
}

/// Root mean square of a - b over the fixes from `first` on.
inline double rms_from(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Eigen::Index first) {
  const Eigen::Index n = a.size() - first;
  return std::sqrt((a - b).tail(n).squaredNorm() / static_cast<double>(n));
}

}  // namespace gnssguard::testing
