// Driver speed and lane model plus kinematic bicycle integration for the synthetic drives.
#include "synth/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gnssguard::synth {
namespace {

constexpr double kStopMarginM = 2.0;        // the driver aims to stop this far before the line
constexpr double kStoppingDecelMps2 = 1.0;  // least braking once committed to stop (no creeping)
constexpr double kStopCaptureM = 5.0;
constexpr double kMinCurveSpeedMps = 3.0;

double wrap(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

CenterlineCursor cursor_at(const Road& road, double station_m) {
  CenterlineCursor cursor = main_road_cursor(road);
  cursor.advance(station_m);
  return cursor;
}

double curve_speed_mps(const RoadPiece& piece, double max_lateral_accel_mps2) {
  const double curvature = std::max(std::abs(piece.curvature_start_1pm), std::abs(piece.curvature_end_1pm));
  if (curvature < 1e-6) return 1e9;
  return std::max(kMinCurveSpeedMps, std::sqrt(max_lateral_accel_mps2 / curvature));
}

}  // namespace

TrueState interpolate_state(const TrueState& a, const TrueState& b, double t_s) {
  const double span = b.t_s - a.t_s;
  const double w = span > 0.0 ? std::clamp((t_s - a.t_s) / span, 0.0, 1.0) : 0.0;
  auto mix = [w](double x, double y) { return x + w * (y - x); };
  TrueState out;
  out.t_s = t_s;
  out.pose.east_m = mix(a.pose.east_m, b.pose.east_m);
  out.pose.north_m = mix(a.pose.north_m, b.pose.north_m);
  out.pose.up_m = mix(a.pose.up_m, b.pose.up_m);
  out.pose.yaw_rad = wrap(a.pose.yaw_rad + w * wrap(b.pose.yaw_rad - a.pose.yaw_rad));
  out.speed_mps = mix(a.speed_mps, b.speed_mps);
  out.accel_forward_mps2 = mix(a.accel_forward_mps2, b.accel_forward_mps2);
  out.yaw_rate_radps = mix(a.yaw_rate_radps, b.yaw_rate_radps);
  out.road_wheel_angle_rad = mix(a.road_wheel_angle_rad, b.road_wheel_angle_rad);
  out.steering_wheel_angle_rad = mix(a.steering_wheel_angle_rad, b.steering_wheel_angle_rad);
  out.pitch_rad = mix(a.pitch_rad, b.pitch_rad);
  return out;
}

DriveSimulator::DriveSimulator(const Road& road, VehicleParameters vehicle, DriverParameters driver,
                               std::uint64_t seed, double start_time_s, double start_station_m)
    : road_(&road),
      vehicle_(vehicle),
      driver_(driver),
      rng_(seed, 101),
      cursor_(cursor_at(road, start_station_m)),
      speed_factor_(driver.speed_factor_sigma, driver.speed_factor_tau_s, rng_),
      lane_offset_(driver.lane_offset_sigma_m, driver.lane_offset_tau_s, rng_),
      speed_factor_mean_(rng_.uniform(driver.speed_factor_mean_low, driver.speed_factor_mean_high)),
      start_time_s_(start_time_s) {
  state_.t_s = start_time_s;
  state_.pose = cursor_.pose();
  state_.speed_mps = std::min(cursor_.piece().speed_limit_mps,
                              curve_speed_mps(cursor_.piece(), vehicle.max_lateral_accel_mps2));
  state_.speed_mps = std::min(state_.speed_mps * speed_factor_mean_, allowed_speed_ahead_mps(1e9));
  lateral_offset_m_ = lane_offset_.value();
  state_.pose.east_m -= lateral_offset_m_ * std::sin(state_.pose.yaw_rad);
  state_.pose.north_m += lateral_offset_m_ * std::cos(state_.pose.yaw_rad);
  state_.pitch_rad = std::atan(cursor_.grade_percent() / 100.0);
}

std::vector<TrueState> DriveSimulator::run_until(double t_end_s) {
  const double dt_s = 1.0 / driver_.internal_rate_hz;
  std::vector<TrueState> states;
  states.reserve(static_cast<std::size_t>(std::max(0.0, (t_end_s - state_.t_s) / dt_s)) + 1);
  // Step count from the grid index, not accumulated time, so segment boundaries do not drift.
  while (state_.t_s < t_end_s - 0.5 * dt_s) {
    step(dt_s);
    states.push_back(state_);
  }
  return states;
}

// The lowest speed the driver allows now, looking at limits, curves and stop lines ahead.
double DriveSimulator::allowed_speed_ahead_mps(double speed_mps) const {
  const double decel = vehicle_.planning_decel_mps2;
  const double horizon_m = speed_mps * speed_mps / (2.0 * decel) + 60.0;
  const auto& pieces = road_->pieces;
  std::size_t index = cursor_.piece_index();
  double distance_m = -cursor_.station_in_piece_m();  // distance from the car to the piece start
  double allowed = 1e9;
  for (std::size_t visited = 0; visited <= pieces.size() && distance_m < horizon_m; ++visited) {
    const RoadPiece& piece = pieces[index];
    const double limit =
        std::min(piece.speed_limit_mps, curve_speed_mps(piece, vehicle_.max_lateral_accel_mps2));
    const double to_start_m = std::max(0.0, distance_m);
    allowed = std::min(allowed, std::sqrt(limit * limit + 2.0 * decel * to_start_m));
    const double to_end_m = distance_m + piece.length_m;
    const double line_station_m = cursor_.station_m() + to_end_m;
    if (piece.stop_at_end && line_station_m > served_stop_station_m_ + 1.0) {
      allowed = std::min(allowed, std::sqrt(2.0 * decel * std::max(0.0, to_end_m - kStopMarginM)));
    }
    distance_m = to_end_m;
    index = (index + 1) % pieces.size();
  }
  return allowed;
}

double DriveSimulator::target_speed_mps() {
  if (stopped_for_s_ >= 0.0) return 0.0;
  const RoadPiece& piece = cursor_.piece();
  const double factor = speed_factor_mean_ + speed_factor_.value();
  const double cruise =
      std::min(piece.speed_limit_mps, curve_speed_mps(piece, vehicle_.max_lateral_accel_mps2));
  return std::min(cruise * factor, allowed_speed_ahead_mps(state_.speed_mps));
}

// Starts the wait at a stop line when the car is slow and close to it; releases it after the dwell.
void DriveSimulator::update_stop_state(double dt_s) {
  if (stopped_for_s_ >= 0.0) {
    if (state_.speed_mps <= 0.0) stopped_for_s_ += dt_s;
    if (stopped_for_s_ >= stop_duration_s_) stopped_for_s_ = -1.0;
    return;
  }
  const RoadPiece& piece = cursor_.piece();
  const double to_line_m = piece.length_m - cursor_.station_in_piece_m();
  const double line_station_m = cursor_.station_m() + to_line_m;
  if (piece.stop_at_end && to_line_m < kStopCaptureM && line_station_m > served_stop_station_m_ + 1.0) {
    stopped_for_s_ = 0.0;
    stop_duration_s_ = rng_.uniform(driver_.stop_duration_min_s, driver_.stop_duration_max_s);
    served_stop_station_m_ = line_station_m;
  }
}

void DriveSimulator::step(double dt_s) {
  speed_factor_.step(dt_s, rng_);
  const double lane_target_m = lane_offset_.step(dt_s, rng_);
  update_stop_state(dt_s);

  // Longitudinal: proportional speed tracking, limited in acceleration and jerk.
  const double v_target = target_speed_mps();
  const double brake_limit = vehicle_.max_brake_mps2;
  double accel_command = std::clamp(driver_.speed_gain_1ps * (v_target - state_.speed_mps), -brake_limit,
                                    vehicle_.max_accel_mps2);
  if (stopped_for_s_ >= 0.0 && state_.speed_mps > 0.0)
    accel_command = std::min(accel_command, -kStoppingDecelMps2);
  const double max_change = vehicle_.max_jerk_mps3 * dt_s;
  double accel = state_.accel_forward_mps2 +
                 std::clamp(accel_command - state_.accel_forward_mps2, -max_change, max_change);
  double speed = state_.speed_mps + accel * dt_s;
  if (speed <= 0.0) {
    speed = 0.0;
    accel = std::max(accel, 0.0) * (v_target > 0.0 ? 1.0 : 0.0);
  }

  // Lateral: curvature feed-forward plus feedback on offset and heading, through a lagged steering.
  const double road_curvature = cursor_.curvature_1pm();
  const double curvature_command = road_curvature +
                                   driver_.lane_gain_1pm2 * (lane_target_m - lateral_offset_m_) -
                                   driver_.heading_gain_1pm * heading_error_rad_;
  const double wheel_command = std::atan(vehicle_.wheelbase_m * curvature_command);
  double wheel = state_.road_wheel_angle_rad +
                 (wheel_command - state_.road_wheel_angle_rad) * dt_s / vehicle_.steering_lag_s;
  const double car_curvature = std::tan(wheel) / vehicle_.wheelbase_m;
  const double mean_speed = 0.5 * (speed + state_.speed_mps);
  const double yaw_rate = mean_speed * car_curvature;

  // Frenet kinematics: station along the road, offset and heading relative to it.
  const double station_step_m =
      mean_speed * std::cos(heading_error_rad_) / (1.0 - road_curvature * lateral_offset_m_) * dt_s;
  lateral_offset_m_ += mean_speed * std::sin(heading_error_rad_) * dt_s;
  heading_error_rad_ = wrap(heading_error_rad_ + yaw_rate * dt_s - road_curvature * station_step_m);
  cursor_.advance(std::max(0.0, station_step_m));

  const PlanePose& centre = cursor_.pose();
  ++step_count_;
  state_.t_s = start_time_s_ + static_cast<double>(step_count_) * dt_s;
  state_.pose.east_m = centre.east_m - lateral_offset_m_ * std::sin(centre.yaw_rad);
  state_.pose.north_m = centre.north_m + lateral_offset_m_ * std::cos(centre.yaw_rad);
  state_.pose.up_m = centre.up_m;
  state_.pose.yaw_rad = wrap(centre.yaw_rad + heading_error_rad_);
  state_.speed_mps = speed;
  state_.accel_forward_mps2 = accel;
  state_.yaw_rate_radps = yaw_rate;
  state_.road_wheel_angle_rad = wheel;
  const double lateral_accel_mps2 = speed * yaw_rate;  // left positive, as the wheel angle
  state_.steering_wheel_angle_rad =
      (wheel + vehicle_.understeer_gradient_rad_per_mps2 * lateral_accel_mps2) * vehicle_.steering_ratio;
  state_.pitch_rad = std::atan(cursor_.grade_percent() / 100.0);
}

}  // namespace gnssguard::synth
