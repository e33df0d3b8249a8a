// u-blox fix and global_pose truth models of the synthetic drives.
#include "synth/gnss_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "geo/enu.hpp"

namespace gnssguard::synth {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kGpsWeekS = 604800.0;
constexpr double kMinMovingSpeedMps = 0.5;  // below this the receiver holds its last bearing
constexpr std::uint64_t kDropStream = 401;
constexpr std::uint64_t kLogLagStream = 402;
constexpr std::uint64_t kPoseTimingStream = 403;

Eigen::Vector3d enu_of(const TrueState& state) {
  return {state.pose.east_m, state.pose.north_m, state.pose.up_m};
}

Eigen::Vector3d velocity_enu(const TrueState& s) {
  const double horizontal = s.speed_mps * std::cos(s.pitch_rad);
  return {horizontal * std::cos(s.pose.yaw_rad), horizontal * std::sin(s.pose.yaw_rad),
          s.speed_mps * std::sin(s.pitch_rad)};
}

// Body forward-right-down axes in ENU (no roll), as the columns of a rotation.
Eigen::Matrix3d enu_from_body_rotation(const TrueState& s) {
  const double cy = std::cos(s.pose.yaw_rad), sy = std::sin(s.pose.yaw_rad);
  const double cp = std::cos(s.pitch_rad), sp = std::sin(s.pitch_rad);
  const Eigen::Vector3d forward(cy * cp, sy * cp, sp);
  const Eigen::Vector3d right(sy, -cy, 0.0);
  Eigen::Matrix3d r;
  r.col(0) = forward;
  r.col(1) = right;
  r.col(2) = forward.cross(right);
  return r;
}

double bearing_deg_of(const TrueState& s) {
  const double bearing = 90.0 - s.pose.yaw_rad / kDegToRad;
  return bearing - 360.0 * std::floor(bearing / 360.0);
}

NpyArray vector_array(std::vector<double> values) {
  const std::size_t rows = values.size();
  return make_npy_float64(std::move(values), {rows});
}

NpyArray matrix_array(std::vector<double> values, std::size_t cols) {
  const std::size_t rows = values.size() / cols;
  return make_npy_float64(std::move(values), {rows, cols});
}

// 10^decimals, exact for the decimals a manifest allows (4..9), so 7 reproduces the u-blox rounding.
double decimal_scale(int decimals) {
  double scale = 1.0;
  for (int k = 0; k < decimals; ++k) scale *= 10.0;
  return scale;
}

}  // namespace

GnssAndPoseModel::GnssAndPoseModel(SensorParameters parameters, std::uint64_t seed, const Geodetic& origin,
                                   RouteClock clock, double start_time_s)
    : parameters_(parameters),
      frame_(origin),
      clock_(clock),
      rng_(seed, 501),
      timing_seed_(mix_seed(seed, 502)),
      bias_east_m_(parameters.gnss_bias_horizontal_sigma_m, parameters.gnss_bias_tau_s,
                   parameters.gnss_bias_smoothing_s, rng_),
      bias_north_m_(parameters.gnss_bias_horizontal_sigma_m, parameters.gnss_bias_tau_s,
                    parameters.gnss_bias_smoothing_s, rng_),
      bias_up_m_(parameters.gnss_bias_vertical_sigma_m, parameters.gnss_bias_tau_s,
                 parameters.gnss_bias_smoothing_s, rng_),
      // The first fix on the receiver's UTC grid (whole ms): for 10 Hz ceil(t x 10) x 100 ms.
      period_ms_(std::round(parameters.gnss_period_s * 1000.0)),
      first_fix_utc_ms_(std::ceil((start_time_s + clock.utc_minus_boot_s) * (1000.0 / period_ms_)) *
                        period_ms_),
      pose_clock_{start_time_s + 0.5 * parameters.pose_period_s, parameters.pose_period_s, 0} {}

void GnssAndPoseModel::generate(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out) {
  generate_gnss(truth, t_end_s, out);
  generate_pose(truth, t_end_s, out);
}

// A raw draw below p drops the epoch unless the previous epoch was dropped (the real segment
// never loses two fixes in a row).
bool GnssAndPoseModel::fix_dropped(std::uint64_t index) const {
  const double p = parameters_.gnss_drop_probability;
  const bool raw = indexed_uniform(timing_seed_, kDropStream, index) < p;
  return raw && (index == 0 || indexed_uniform(timing_seed_, kDropStream, index - 1) >= p);
}

void GnssAndPoseModel::generate_gnss(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out) {
  const SensorParameters& p = parameters_;
  std::vector<double> t_log, rows;
  for (;; ++next_fix_) {
    const std::uint64_t n = next_fix_;
    const double utc_ms = first_fix_utc_ms_ + period_ms_ * static_cast<double>(n);
    const double fix_boot_s = utc_ms / 1000.0 - clock_.utc_minus_boot_s;
    const double jitter = std::clamp(p.gnss_log_jitter_s * indexed_normal(timing_seed_, kLogLagStream, n),
                                     p.gnss_log_jitter_min_s, p.gnss_log_jitter_max_s);
    const double t = fix_boot_s + p.gnss_log_lag_s + jitter;
    if (t >= t_end_s) break;
    // The bias evolves every epoch, dropped or not.
    const Eigen::Vector3d bias(bias_east_m_.step(p.gnss_period_s, rng_),
                               bias_north_m_.step(p.gnss_period_s, rng_),
                               bias_up_m_.step(p.gnss_period_s, rng_));
    if (fix_dropped(n)) continue;
    const TrueState s = truth.at(fix_boot_s);
    const Eigen::Vector3d noise(p.gnss_noise_horizontal_m * rng_.normal(),
                                p.gnss_noise_horizontal_m * rng_.normal(),
                                p.gnss_noise_vertical_m * rng_.normal());
    // A receiver in static hold (or a logger at 6 decimals) repeats the standing car's fix exactly.
    const bool hold = s.speed_mps < p.static_hold_speed_mps && held_fix_.has_value();
    const Geodetic fix = hold ? *held_fix_ : frame_.geodetic_from_enu(enu_of(s) + bias + noise);
    if (p.static_hold_speed_mps > 0.0) held_fix_ = fix;
    const double speed =
        std::abs(s.speed_mps * std::cos(s.pitch_rad) + p.gnss_speed_noise_mps * rng_.normal());
    const double bearing_noise = p.gnss_bearing_noise_deg * rng_.normal();
    if (s.speed_mps >= kMinMovingSpeedMps) {
      const double bearing = bearing_deg_of(s) + bearing_noise;
      last_bearing_deg_ = bearing - 360.0 * std::floor(bearing / 360.0);
    }
    // u-blox units: 1e-7 deg (position_decimals), mm, float32 speed and bearing, integer ms.
    const double position_scale = decimal_scale(p.position_decimals);
    rows.insert(rows.end(),
                {std::round(fix.lat_deg * position_scale) / position_scale,
                 std::round(fix.lon_deg * position_scale) / position_scale, round_to_float32(speed), utc_ms,
                 std::round(fix.height_m * 1000.0) / 1000.0, round_to_float32(last_bearing_deg_)});
    t_log.push_back(t);
  }
  out.streams["processed_log/GNSS/live_gnss_ublox"] = {vector_array(std::move(t_log)),
                                                       matrix_array(std::move(rows), 6)};
}

void GnssAndPoseModel::generate_pose(const TrajectoryWindow& truth, double t_end_s, SegmentArrays& out) {
  const SensorParameters& p = parameters_;
  const Eigen::Matrix3d ecef_from_enu = frame_.enu_from_ecef_rotation().transpose();
  std::vector<double> times, gps_times, positions, velocities, orientations;
  for (;; ++pose_clock_.next_index) {
    const std::uint64_t k = pose_clock_.next_index;
    const double jitter = p.pose_jitter_s * (2.0 * indexed_uniform(timing_seed_, kPoseTimingStream, k) - 1.0);
    const double t = pose_clock_.first_s + static_cast<double>(k) * pose_clock_.period_s + jitter;
    if (t >= t_end_s) break;
    const TrueState s = truth.at(t);
    const double gps_s = t + clock_.utc_minus_boot_s + kGpsMinusUtcS - kGpsEpochUnixS;
    const double week = std::floor(gps_s / kGpsWeekS);
    const Eigen::Vector3d position = frame_.ecef_from_enu(enu_of(s));
    const Eigen::Vector3d velocity = ecef_from_enu * velocity_enu(s);
    const Eigen::Quaterniond attitude(ecef_from_enu * enu_from_body_rotation(s));
    times.push_back(t);
    gps_times.insert(gps_times.end(), {week, gps_s - week * kGpsWeekS});
    positions.insert(positions.end(), {position.x(), position.y(), position.z()});
    velocities.insert(velocities.end(), {velocity.x(), velocity.y(), velocity.z()});
    orientations.insert(orientations.end(), {attitude.w(), attitude.x(), attitude.y(), attitude.z()});
  }
  out.global_pose["global_pose/frame_times"] = vector_array(std::move(times));
  out.global_pose["global_pose/frame_gps_times"] = matrix_array(std::move(gps_times), 2);
  out.global_pose["global_pose/frame_positions"] = matrix_array(std::move(positions), 3);
  out.global_pose["global_pose/frame_velocities"] = matrix_array(std::move(velocities), 3);
  out.global_pose["global_pose/frame_orientations"] = matrix_array(std::move(orientations), 4);
}

}  // namespace gnssguard::synth
