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
  return profile;
}

}  // namespace

const std::vector<std::string>& profile_names() {
  static const std::vector<std::string> names = {"comma", "phone-urban"};
  return names;
}

const std::vector<std::string>& profile_override_keys() {
  static const std::vector<std::string> keys = {
      "position_decimals",      "position_noise_m", "static_hold_speed_mps", "dropped_epoch_probability",
      "gyro_rate_hz",           "gyro_noise_radps", "gyro_bias_radps",       "gyro_scale",
      "gyro_scale_sigma",       "gyro_scale_tau_s", "gyro_wobble_radps",     "gyro_wobble_tau_s",
      "can_speed_scale",        "can_latency_s",    "stop_duration_min_s",   "stop_duration_max_s",
      "max_lateral_accel_mps2", "max_accel_mps2",   "max_brake_mps2",        "gnss_rate_hz"};
  return keys;
}

SynthProfile named_profile(const std::string& name, const std::string& manifest_file,
                           const std::string& key) {
  if (name == "comma") return SynthProfile{};
  if (name == "phone-urban") return phone_urban_profile();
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
  VehicleParameters& v = p.vehicle;
  v.max_lateral_accel_mps2 = section.number("max_lateral_accel_mps2", v.max_lateral_accel_mps2, 0.5, 8.0);
  v.max_accel_mps2 = section.number("max_accel_mps2", v.max_accel_mps2, 0.3, 6.0);
  v.max_brake_mps2 = section.number("max_brake_mps2", v.max_brake_mps2, 0.5, 9.0);
  return p;
}

}  // namespace gnssguard::synth
