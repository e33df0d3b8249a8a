// Measuring a segment's stream rates, GNSS error against global_pose truth and sensor noise.
#include "synth/calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "core/error.hpp"
#include "geo/enu.hpp"
#include "geo/haversine.hpp"
#include "io/npy.hpp"
#include "signal/interpolate.hpp"
#include "stats/moments.hpp"
#include "stats/percentile.hpp"
#include "synth/gnss_model.hpp"

namespace gnssguard::synth {
namespace {

using Vector = std::vector<double>;
constexpr int kMovingMeanHalfWidth = 10;    // 21 samples: about 0.2 s of CAN or IMU
constexpr double kMinMovingSpeedMps = 2.0;  // heading and speed ratios are undefined when stopped

NpyArray load(const std::filesystem::path& dir, const std::string& name) { return read_npy(dir / name); }

Vector column(const NpyArray& array, std::size_t col) {
  Vector out(array.rows());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = array.at(i, col);
  return out;
}

// Linear interpolation; NaN outside the samples (signal/interpolate.hpp never extrapolates).
double interpolate(const Vector& t, const Vector& v, double query) {
  const Eigen::Map<const Eigen::VectorXd> t_map(t.data(), static_cast<Eigen::Index>(t.size()));
  const Eigen::Map<const Eigen::VectorXd> v_map(v.data(), static_cast<Eigen::Index>(v.size()));
  return interpolate_linear(t_map, v_map, query);
}

StreamTiming timing_of(const Vector& t) {
  StreamTiming timing;
  timing.samples = t.size();
  if (t.size() < 2) return timing;
  Vector dt(t.size() - 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) dt[i] = t[i + 1] - t[i];
  timing.rate_hz = static_cast<double>(t.size() - 1) / (t.back() - t.front());
  timing.dt_min_s = *std::min_element(dt.begin(), dt.end());
  timing.dt_max_s = *std::max_element(dt.begin(), dt.end());
  timing.dt_median_s = finite_percentile(dt, 50.0);
  timing.dt_std_s = population_standard_deviation(dt);
  return timing;
}

ErrorSummary summarise(const Vector& errors) {
  Vector absolute(errors.size());
  std::transform(errors.begin(), errors.end(), absolute.begin(), [](double e) { return std::abs(e); });
  return {mean(errors), mean(absolute), finite_percentile(absolute, 99.0),
          *std::max_element(absolute.begin(), absolute.end())};
}

// Std of the signal minus its centred moving mean: the white noise the models add (plus quantisation).
double high_pass_noise(const Vector& v) {
  Vector residual;
  for (std::size_t i = kMovingMeanHalfWidth; i + kMovingMeanHalfWidth < v.size(); ++i) {
    double sum = 0.0;
    for (std::size_t j = i - kMovingMeanHalfWidth; j <= i + kMovingMeanHalfWidth; ++j) sum += v[j];
    residual.push_back(v[i] - sum / (2 * kMovingMeanHalfWidth + 1));
  }
  return population_standard_deviation(residual);
}

struct Truth {
  Vector frame_t_s, utc_s, x, y, z, vx, vy, vz;
};

Truth load_truth(const std::filesystem::path& dir) {
  Truth truth;
  truth.frame_t_s = load(dir, "global_pose/frame_times").values;
  const NpyArray gps = load(dir, "global_pose/frame_gps_times");
  const NpyArray positions = load(dir, "global_pose/frame_positions");
  const NpyArray velocities = load(dir, "global_pose/frame_velocities");
  for (std::size_t i = 0; i < gps.rows(); ++i) {
    truth.utc_s.push_back(kGpsEpochUnixS + gps.at(i, 0) * 604800.0 + gps.at(i, 1) - kGpsMinusUtcS);
  }
  truth.x = column(positions, 0), truth.y = column(positions, 1), truth.z = column(positions, 2);
  truth.vx = column(velocities, 0), truth.vy = column(velocities, 1), truth.vz = column(velocities, 2);
  return truth;
}

Geodetic truth_at(const Truth& truth, const Vector& clock, double t) {
  return geodetic_from_ecef(Eigen::Vector3d(interpolate(clock, truth.x, t), interpolate(clock, truth.y, t),
                                            interpolate(clock, truth.z, t)));
}

Vector step_errors(const NpyArray& fixes, const Truth& truth, const Vector& clock, const Vector& fix_times) {
  Vector errors;
  for (std::size_t i = 0; i + 1 < fixes.rows(); ++i) {
    if (fix_times[i] < clock.front() || fix_times[i + 1] > clock.back()) continue;  // no truth there
    const double gnss_step =
        haversine_distance_m(fixes.at(i, 0), fixes.at(i, 1), fixes.at(i + 1, 0), fixes.at(i + 1, 1));
    const Geodetic a = truth_at(truth, clock, fix_times[i]), b = truth_at(truth, clock, fix_times[i + 1]);
    errors.push_back(gnss_step - haversine_distance_m(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg));
  }
  return errors;
}

void measure_gnss(const std::filesystem::path& dir, const Truth& truth, SegmentStatistics& s) {
  const Vector t = load(dir, "processed_log/GNSS/live_gnss_ublox/t").values;
  const NpyArray fixes = load(dir, "processed_log/GNSS/live_gnss_ublox/value");
  s.gnss = timing_of(t);
  const Vector utc_s = [&] {
    Vector u = column(fixes, 3);
    for (double& x : u) x /= 1000.0;
    return u;
  }();
  std::size_t dropped = 0;
  Vector steps;
  for (std::size_t i = 0; i + 1 < utc_s.size(); ++i) dropped += utc_s[i + 1] - utc_s[i] > 0.15 ? 1 : 0;
  s.dropped_epoch_fraction = static_cast<double>(dropped) / static_cast<double>(utc_s.size() - 1);
  Vector clock_offsets(truth.utc_s.size());
  for (std::size_t i = 0; i < clock_offsets.size(); ++i)
    clock_offsets[i] = truth.utc_s[i] - truth.frame_t_s[i];
  const double utc_minus_frame = mean(clock_offsets);
  Vector lags(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) lags[i] = t[i] - (utc_s[i] - utc_minus_frame);
  s.gnss_log_lag_mean_s = mean(lags);
  s.gnss_log_lag_std_s = population_standard_deviation(lags);
  s.step_error_utc_m = summarise(step_errors(fixes, truth, truth.utc_s, utc_s));
  s.step_error_log_time_m = summarise(step_errors(fixes, truth, truth.frame_t_s, t));
  Vector horizontal;
  for (std::size_t i = 0; i < fixes.rows(); ++i) {
    if (i + 1 < fixes.rows())
      steps.push_back(
          haversine_distance_m(fixes.at(i, 0), fixes.at(i, 1), fixes.at(i + 1, 0), fixes.at(i + 1, 1)));
    if (utc_s[i] < truth.utc_s.front() || utc_s[i] > truth.utc_s.back()) continue;
    const EnuFrame frame(truth_at(truth, truth.utc_s, utc_s[i]));
    const Eigen::Vector3d enu =
        frame.enu_from_geodetic(Geodetic{fixes.at(i, 0), fixes.at(i, 1), fixes.at(i, 4)});
    horizontal.push_back(std::hypot(enu.x(), enu.y()));
  }
  s.horizontal_error_m = summarise(horizontal);
  const Vector speed = column(fixes, 2);
  s.gnss_speed_min_mps = *std::min_element(speed.begin(), speed.end());
  s.gnss_speed_max_mps = *std::max_element(speed.begin(), speed.end());
  s.gnss_step_min_m = *std::min_element(steps.begin(), steps.end());
  s.gnss_step_max_m = *std::max_element(steps.begin(), steps.end());
  const Vector can_t = load(dir, "processed_log/CAN/speed/t").values;
  const Vector can_v = load(dir, "processed_log/CAN/speed/value").values;
  double cross = 0.0, square = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double can_speed = interpolate(can_t, can_v, t[i]);
    if (speed[i] < kMinMovingSpeedMps || std::isnan(can_speed)) continue;  // |v + noise| biased when stopped
    cross += can_speed * speed[i];
    square += speed[i] * speed[i];
  }
  s.can_gnss_speed_ratio = cross / square;
}

void measure_vehicle_sensors(const std::filesystem::path& dir, SegmentStatistics& s) {
  const Vector can_t = load(dir, "processed_log/CAN/speed/t").values;
  s.can_speed = timing_of(can_t);
  s.can_speed_noise_mps = high_pass_noise(load(dir, "processed_log/CAN/speed/value").values);
  s.steering = timing_of(load(dir, "processed_log/CAN/steering_angle/t").values);
  s.steering_noise_deg = high_pass_noise(load(dir, "processed_log/CAN/steering_angle/value").values);
  s.accelerometer = timing_of(load(dir, "processed_log/IMU/accelerometer/t").values);
  s.gyro = timing_of(load(dir, "processed_log/IMU/gyro/t").values);
  const NpyArray accel = load(dir, "processed_log/IMU/accelerometer/value");
  const NpyArray gyro = load(dir, "processed_log/IMU/gyro/value");
  for (std::size_t axis = 0; axis < 3; ++axis) {
    s.accel_mean_mps2.push_back(mean(column(accel, axis)));
    s.accel_noise_mps2.push_back(high_pass_noise(column(accel, axis)));
    s.gyro_mean_radps.push_back(mean(column(gyro, axis)));
    s.gyro_noise_radps.push_back(high_pass_noise(column(gyro, axis)));
  }
}

// Correlation of the gyro's down axis (sign flipped) with the truth's counter-clockwise yaw rate,
// both averaged over 1 s: checks the axis and sign convention.
double yaw_rate_correlation(const std::filesystem::path& dir, const Truth& truth) {
  const Vector gyro_t = load(dir, "processed_log/IMU/gyro/t").values;
  const Vector gyro_down = column(load(dir, "processed_log/IMU/gyro/value"), 2);
  const EnuFrame frame(geodetic_from_ecef(Eigen::Vector3d(truth.x[0], truth.y[0], truth.z[0])));
  Vector truth_rate, gyro_rate;
  for (std::size_t i = 0; i + 20 < truth.frame_t_s.size(); i += 20) {
    auto yaw = [&](std::size_t k) {
      const Eigen::Vector3d v =
          frame.enu_from_ecef_rotation() * Eigen::Vector3d(truth.vx[k], truth.vy[k], truth.vz[k]);
      return std::atan2(v.y(), v.x());
    };
    auto speed = [&](std::size_t k) { return std::hypot(truth.vx[k], std::hypot(truth.vy[k], truth.vz[k])); };
    if (speed(i) < kMinMovingSpeedMps || speed(i + 20) < kMinMovingSpeedMps) continue;
    const double span = truth.frame_t_s[i + 20] - truth.frame_t_s[i];
    truth_rate.push_back(std::remainder(yaw(i + 20) - yaw(i), 2.0 * std::numbers::pi) / span);
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < gyro_t.size(); ++k) {
      if (gyro_t[k] >= truth.frame_t_s[i] && gyro_t[k] < truth.frame_t_s[i + 20])
        sum -= gyro_down[k], ++count;
    }
    gyro_rate.push_back(count > 0 ? sum / count : 0.0);
  }
  const double mt = mean(truth_rate), mg = mean(gyro_rate);
  double cov = 0.0, vt = 0.0, vg = 0.0;
  for (std::size_t i = 0; i < truth_rate.size(); ++i) {
    cov += (truth_rate[i] - mt) * (gyro_rate[i] - mg);
    vt += (truth_rate[i] - mt) * (truth_rate[i] - mt);
    vg += (gyro_rate[i] - mg) * (gyro_rate[i] - mg);
  }
  return cov / std::sqrt(vt * vg);
}

}  // namespace

SteeringYawSamples read_steering_yaw_samples(const std::filesystem::path& segment_dir) {
  const NpyArray gyro = load(segment_dir, "processed_log/IMU/gyro/value");
  if (gyro.rows() == 0 || gyro.cols() != 3) {
    throw DataError((segment_dir / "processed_log/IMU/gyro/value").string(), "",
                    fmt::format("expected (N, 3) gyro samples, found {} x {}", gyro.rows(), gyro.cols()));
  }
  auto vector = [](const Vector& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), std::ssize(v)); };
  const Vector t_gyro = load(segment_dir, "processed_log/IMU/gyro/t").values;
  Vector yaw = column(gyro, 2);
  for (double& x : yaw) x = -x;  // the down axis is clockwise positive
  const Vector t_speed = load(segment_dir, "processed_log/CAN/speed/t").values;
  const Vector speed = load(segment_dir, "processed_log/CAN/speed/value").values;
  const Vector t_steer = load(segment_dir, "processed_log/CAN/steering_angle/t").values;
  const Vector steer = load(segment_dir, "processed_log/CAN/steering_angle/value").values;
  return naming_file(segment_dir.string(), [&] {
    return steering_yaw_samples(vector(t_gyro), vector(yaw), vector(t_speed), vector(speed), vector(t_steer),
                                vector(steer));
  });
}

SegmentStatistics measure_segment_statistics(const std::filesystem::path& segment_dir) {
  SegmentStatistics statistics;
  const Truth truth = load_truth(segment_dir);
  if (truth.frame_t_s.size() < 40) {
    throw DataError((segment_dir / "global_pose/frame_times").string(), "",
                    fmt::format("expected at least 40 frames, found {}", truth.frame_t_s.size()));
  }
  statistics.pose = timing_of(truth.frame_t_s);
  measure_gnss(segment_dir, truth, statistics);
  measure_vehicle_sensors(segment_dir, statistics);
  statistics.yaw_rate_gyro_correlation = yaw_rate_correlation(segment_dir, truth);
  return statistics;
}

}  // namespace gnssguard::synth
