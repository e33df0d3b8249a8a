// Named receiver and vehicle profiles, and their manifest overrides.
#include "synth/profile.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace gnssguard::synth {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::size_t kDownAxis = 2;
constexpr std::uint64_t kRouteVariationStream = 305;

// Steering as a real car reports it against its yaw rate, measured on the two real drives
// (docs/synthetic-data.md, "Steering"): the comma car's steering leads its gyro by about 50 ms (the
// yaw follows the wheels), the BMW's logger steering trails its phone by 75 ms (60 ms of it the
// CAN latency); the BMW's ratio 14.7 and understeer about 0.003 rad per m/s^2 are fitted there;
// the comma minute is too straight to fit either, so passenger-car values (detection notes) are used.
void comma_steering(SynthProfile& profile) {
  profile.vehicle.steering_ratio = 15.3;  // the comma2k19 car's, 2 % off the detectors' nominal 15
  profile.vehicle.understeer_gradient_rad_per_mps2 = 0.004;
  profile.sensors.steering_latency_s = -0.05;
  profile.route_variation = {1.0, 0.01, 0.001};  // offset "a degree or two", ratio 1 %, load
}

void bmw_steering(SynthProfile& profile) {
  profile.vehicle.steering_ratio = 14.7;
  profile.vehicle.understeer_gradient_rad_per_mps2 = 0.003;
  profile.sensors.steering_offset_deg = -0.45;
  profile.sensors.steering_latency_s = 0.015;  // after can_latency_s 0.06
  profile.route_variation = {1.0, 0.01, 0.0007};
}

// The second real drive of issue 12 (as measured there, docs/synthetic-data.md): a logger writing 6 decimals,
// a phone gyro on the dashboard at about 10 Hz projected on the vertical (scale 10-20 % off,
// correlation 0.8-0.9 with the course rate, bias about 0.1 deg/s), CAN 1-2 % low with up to
// 0.1 s latency, urban driving standing a quarter of the time with sharp turns at 5-12 m/s.
SynthProfile phone_urban_profile() {
  SynthProfile profile;
  profile.name = "phone-urban";
  SensorParameters& s = profile.sensors;
  s.position_decimals = 6;
  s.static_hold_speed_mps = 0.05;
  s.gyro_rate_hz = 10.0;
  s.gyro_noise_radps[kDownAxis] = 0.02;
  s.gyro_bias_radps[kDownAxis] = -0.1 * kDegToRad;  // down axis: clockwise positive, so a left drift
  s.gyro_scale = 0.85;
  s.gyro_scale_sigma = 0.08;
  s.gyro_scale_tau_s = 5.0;
  s.gyro_wobble_radps = 0.045;
  s.gyro_wobble_tau_s = 1.0;
  s.can_speed_scale = 0.985;
  s.can_latency_s = 0.06;
  profile.driver.stop_duration_min_s = 8.0;
  profile.driver.stop_duration_max_s = 22.0;
  profile.vehicle.max_lateral_accel_mps2 = 3.5;
  profile.vehicle.max_accel_mps2 = 2.0;
  profile.vehicle.max_brake_mps2 = 3.5;
  bmw_steering(profile);
  return profile;
}

// phone-urban with the phone gyro the BMW drive shows: its steering explains the phone's yaw rate
// with correlation 0.972 and a residual of 0.019 rad/s (0.012 after 1 s), where phone-urban's
// wobble alone (0.045 rad/s) would leave more than 0.045; the slope gives a scale near 1. White
// noise and wobble are set so the synthetic residual is the BMW's (steering_residual_test.cpp).
SynthProfile phone_bmw_profile() {
  SynthProfile profile = phone_urban_profile();
  profile.name = "phone-bmw";
  SensorParameters& s = profile.sensors;
  s.gyro_noise_radps[kDownAxis] = 0.012;
  s.gyro_scale = 1.0;
  s.gyro_scale_sigma = 0.03;
  s.gyro_wobble_radps = 0.01;
  return profile;
}

}  // namespace

SynthProfile comma_profile() {
  SynthProfile profile;
  comma_steering(profile);
  return profile;
}

const std::vector<std::string>& profile_names() {
  static const std::vector<std::string> names = {"comma", "phone-urban", "phone-bmw"};
  return names;
}

const std::vector<std::string>& profile_override_keys() {
  static const std::vector<std::string> keys = {
      "position_decimals", "position_noise_m", "static_hold_speed_mps", "dropped_epoch_probability",
      "gyro_rate_hz", "gyro_noise_radps", "gyro_bias_radps", "gyro_scale", "gyro_scale_sigma",
      "gyro_scale_tau_s", "gyro_wobble_radps", "gyro_wobble_tau_s", "can_speed_scale", "can_latency_s",
      "stop_duration_min_s", "stop_duration_max_s", "max_lateral_accel_mps2", "max_accel_mps2",
      "max_brake_mps2", "gnss_rate_hz",
      // The steering a real car reports against its yaw rate (docs/synthetic-data.md, "Steering").
      "steering_offset_deg", "steering_offset_sigma_deg", "steering_noise_deg", "steering_quantum_deg",
      "steering_latency_s", "steering_ratio", "steering_ratio_sigma", "understeer_gradient_rad_per_mps2",
      "understeer_gradient_sigma_rad_per_mps2"};
  return keys;
}

SynthProfile drawn_for_route(SynthProfile profile, std::uint64_t route_seed) {
  RandomStream rng(route_seed, kRouteVariationStream);
  const RouteVariation& spread = profile.route_variation;
  profile.sensors.steering_offset_deg += spread.steering_offset_sigma_deg * rng.normal();
  profile.vehicle.steering_ratio *= 1.0 + spread.steering_ratio_sigma * rng.normal();
  double& understeer = profile.vehicle.understeer_gradient_rad_per_mps2;
  understeer = std::max(0.0, understeer + spread.understeer_gradient_sigma_rad_per_mps2 * rng.normal());
  return profile;
}

SynthProfile named_profile(const std::string& name, const std::string& manifest_file,
                           const std::string& key) {
  if (name == "comma") return comma_profile();
  if (name == "phone-urban") return phone_urban_profile();
  if (name == "phone-bmw") return phone_bmw_profile();
  throw ConfigError(
      manifest_file, key,
      fmt::format("unknown profile \"{}\" (known: {})", name, fmt::join(profile_names(), ", ")));
}

SynthProfile read_profile(ManifestSection& section, const SynthProfile& base) {
  SynthProfile p = section.has("profile")
                       ? named_profile(section.string("profile", base.name, profile_names()), section.file(),
                                       section.key_name("profile"))
                       : base;
  SensorParameters& s = p.sensors;
  s.position_decimals = static_cast<int>(section.integer("position_decimals", s.position_decimals, 4, 9));
  s.gnss_noise_horizontal_m = section.number("position_noise_m", s.gnss_noise_horizontal_m, 0.0, 10.0);
  s.static_hold_speed_mps = section.number("static_hold_speed_mps", s.static_hold_speed_mps, 0.0, 2.0);
  s.gnss_drop_probability = section.number("dropped_epoch_probability", s.gnss_drop_probability, 0.0, 0.5);
  if (section.has("gnss_rate_hz")) {
    // A receiver's epoch is whole milliseconds on the UTC clock (5 Hz: 200 ms, 20 Hz: 50 ms).
    const double rate_hz = section.number("gnss_rate_hz", 10.0, 1.0, 50.0);
    const double period_ms = 1000.0 / rate_hz;
    if (std::abs(period_ms - std::round(period_ms)) > 1e-9) {
      throw ConfigError(section.file(), section.key_name("gnss_rate_hz"),
                        fmt::format("{} Hz has no whole-millisecond epoch (utc_timestamp is in ms); e.g. 5, "
                                    "10 or 20",
                                    rate_hz));
    }
    s.gnss_period_s = std::round(period_ms) / 1000.0;
  }
  s.gyro_rate_hz = section.number("gyro_rate_hz", s.gyro_rate_hz, 0.0, 1000.0);
  if (s.gyro_rate_hz != 0.0 && s.gyro_rate_hz < 1.0) {
    throw ConfigError(section.file(), section.key_name("gyro_rate_hz"),
                      fmt::format("{} is below 1 Hz (0: with the accelerometer)", s.gyro_rate_hz));
  }
  s.gyro_noise_radps[kDownAxis] = section.number("gyro_noise_radps", s.gyro_noise_radps[kDownAxis], 0.0, 1.0);
  s.gyro_bias_radps[kDownAxis] = section.number("gyro_bias_radps", s.gyro_bias_radps[kDownAxis], -0.1, 0.1);
  s.gyro_scale = section.number("gyro_scale", s.gyro_scale, 0.5, 1.5);
  s.gyro_scale_sigma = section.number("gyro_scale_sigma", s.gyro_scale_sigma, 0.0, 0.5);
  s.gyro_scale_tau_s = section.number("gyro_scale_tau_s", s.gyro_scale_tau_s, 0.1, 3600.0);
  s.gyro_wobble_radps = section.number("gyro_wobble_radps", s.gyro_wobble_radps, 0.0, 1.0);
  s.gyro_wobble_tau_s = section.number("gyro_wobble_tau_s", s.gyro_wobble_tau_s, 0.01, 3600.0);
  s.can_speed_scale = section.number("can_speed_scale", s.can_speed_scale, 0.9, 1.1);
  s.can_latency_s = section.number("can_latency_s", s.can_latency_s, 0.0, 0.5);
  DriverParameters& d = p.driver;
  d.stop_duration_min_s = section.number("stop_duration_min_s", d.stop_duration_min_s, 0.0, 600.0);
  d.stop_duration_max_s = section.number("stop_duration_max_s", d.stop_duration_max_s, 0.0, 600.0);
  if (d.stop_duration_max_s < d.stop_duration_min_s) {
    throw ConfigError(
        section.file(), section.key_name("stop_duration_max_s"),
        fmt::format("{} is below stop_duration_min_s {}", d.stop_duration_max_s, d.stop_duration_min_s));
  }
  s.steering_offset_deg = section.number("steering_offset_deg", s.steering_offset_deg, -10.0, 10.0);
  s.steering_noise_deg = section.number("steering_noise_deg", s.steering_noise_deg, 0.0, 5.0);
  s.steering_quantum_deg = section.number("steering_quantum_deg", s.steering_quantum_deg, 0.001, 2.0);
  s.steering_latency_s = section.number("steering_latency_s", s.steering_latency_s, -0.5, 0.5);
  RouteVariation& r = p.route_variation;
  r.steering_offset_sigma_deg =
      section.number("steering_offset_sigma_deg", r.steering_offset_sigma_deg, 0.0, 10.0);
  r.steering_ratio_sigma = section.number("steering_ratio_sigma", r.steering_ratio_sigma, 0.0, 0.2);
  r.understeer_gradient_sigma_rad_per_mps2 = section.number(
      "understeer_gradient_sigma_rad_per_mps2", r.understeer_gradient_sigma_rad_per_mps2, 0.0, 0.02);
  VehicleParameters& v = p.vehicle;
  v.steering_ratio = section.number("steering_ratio", v.steering_ratio, 8.0, 25.0);
  v.understeer_gradient_rad_per_mps2 =
      section.number("understeer_gradient_rad_per_mps2", v.understeer_gradient_rad_per_mps2, 0.0, 0.02);
  v.max_lateral_accel_mps2 = section.number("max_lateral_accel_mps2", v.max_lateral_accel_mps2, 0.5, 8.0);
  v.max_accel_mps2 = section.number("max_accel_mps2", v.max_accel_mps2, 0.3, 6.0);
  v.max_brake_mps2 = section.number("max_brake_mps2", v.max_brake_mps2, 0.5, 9.0);
  return p;
}

}  // namespace gnssguard::synth
