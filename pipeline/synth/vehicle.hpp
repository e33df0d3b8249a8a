// The synthetic car and its driver: a speed model (cruise at a varying fraction of the limit, smooth
// acceleration and braking, curve speeds, stops at junctions), lane keeping with a small lateral
// wander, and a kinematic bicycle model (Rajamani, Vehicle Dynamics and Control, 2012, section 2.2)
// integrated in road (Frenet) coordinates at a fine rate, giving the true pose and motion.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vehicle_geometry.hpp"
#include "synth/gauss_markov.hpp"
#include "synth/road.hpp"

namespace gnssguard::synth {

struct VehicleParameters {
  double wheelbase_m = kWheelbaseM;
  /// Steering-wheel angle / road-wheel angle of this car (each route draws its own around the
  /// profile's: synth/profile.hpp); the detectors' bicycle model assumes kSteeringRatio.
  double steering_ratio = kSteeringRatio;
  /// Understeer gradient: the driver holds the road wheels this much further than the kinematic
  /// angle per m/s^2 of lateral acceleration (passenger cars 0.0035-0.007 rad per m/s^2, 2-4 deg/g).
  /// Only the steering angle it reports changes: the path is the same.
  double understeer_gradient_rad_per_mps2 = 0.0;
  double steering_lag_s = 0.15;      ///< first-order lag of the steering actuator (the driver's hands)
  double max_accel_mps2 = 1.5;       ///< comfortable acceleration
  double max_brake_mps2 = 3.0;       ///< firmest braking the driver uses
  double planning_decel_mps2 = 1.2;  ///< deceleration the driver plans with before curves and stops
  double max_jerk_mps3 = 2.0;
  double max_lateral_accel_mps2 = 2.0;  ///< sets the speed in curves
};

struct DriverParameters {
  double speed_factor_mean_low = 0.92;  ///< each drive cruises at U(low, high) times the limit...
  double speed_factor_mean_high = 1.04;
  double speed_factor_sigma = 0.03;  ///< ...with this Gauss-Markov variation
  double speed_factor_tau_s = 30.0;
  double speed_gain_1ps = 0.8;       ///< speed error to acceleration command
  double lane_offset_sigma_m = 0.2;  ///< lateral wander around the lane centre
  double lane_offset_tau_s = 8.0;
  double lane_gain_1pm2 = 0.01;  ///< lateral-offset feedback (settles over about 30 m)
  double heading_gain_1pm = 0.14;
  double stop_duration_min_s = 2.0;
  double stop_duration_max_s = 8.0;
  double internal_rate_hz = 200.0;
};

/// The true state of the car at one instant (boot-clock time), in the road origin's tangent plane.
struct TrueState {
  double t_s = 0.0;
  PlanePose pose;  ///< rear-axle centre; yaw counter-clockwise from east
  double speed_mps = 0.0;
  double accel_forward_mps2 = 0.0;
  double yaw_rate_radps = 0.0;        ///< counter-clockwise positive
  double road_wheel_angle_rad = 0.0;  ///< left positive
  /// (road-wheel angle + understeer gradient x lateral acceleration) x the steering ratio
  double steering_wheel_angle_rad = 0.0;
  double pitch_rad = 0.0;  ///< nose up positive (road grade)
};

/// Linear interpolation of the state at t_s (yaw interpolated on the shortest arc).
TrueState interpolate_state(const TrueState& a, const TrueState& b, double t_s);

/// Drives a car along a road from a start station. State is O(1); call run_until repeatedly to
/// continue the same drive segment after segment.
class DriveSimulator {
 public:
  DriveSimulator(const Road& road, VehicleParameters vehicle, DriverParameters driver, std::uint64_t seed,
                 double start_time_s, double start_station_m);

  /// Advances to t_end_s and returns the states after the current one, one per internal step.
  std::vector<TrueState> run_until(double t_end_s);
  const TrueState& state() const { return state_; }
  double station_m() const { return cursor_.station_m(); }
  const PlanePose& centerline_pose() const { return cursor_.pose(); }

 private:
  void step(double dt_s);
  double target_speed_mps();
  double allowed_speed_ahead_mps(double speed_mps) const;
  void update_stop_state(double dt_s);

  const Road* road_;
  VehicleParameters vehicle_;
  DriverParameters driver_;
  RandomStream rng_;
  CenterlineCursor cursor_;
  GaussMarkov speed_factor_;
  GaussMarkov lane_offset_;
  double speed_factor_mean_;
  TrueState state_;
  double lateral_offset_m_ = 0.0;   ///< left of the centerline
  double heading_error_rad_ = 0.0;  ///< car yaw minus road yaw
  double stopped_for_s_ = -1.0;     ///< >= 0 while waiting at a stop line
  double stop_duration_s_ = 0.0;
  double served_stop_station_m_ = -1.0;  ///< the stop line just served (ignored until passed)
  double start_time_s_;
  std::uint64_t step_count_ = 0;
};

}  // namespace gnssguard::synth
