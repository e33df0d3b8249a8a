// The noise each detector residual carries on a clean drive, as a standard deviation per fix, so a
// residual divided by it is a unit-variance statistic and one threshold holds across speed, time
// step, turn rate and drive. Derivations and the values fitted on the real segment: docs/noise-models.md.
#pragma once

namespace gnssguard {

/// Sensor noise parameters (1 sigma). GNSS position error = white part + a slowly varying part
/// modelled as a random walk (comma's u-blox: about 2 m of bias that moves by centimetres per second).
struct NoiseModel {
  double position_white_m = 0.01;    ///< white part of each fix's error, per axis
  double position_walk_m2ps = 1e-3;  ///< random-walk density of the slow part, m^2/s per axis
  double position_drift_mps = 0.0;   ///< rate of change of the slow part (comma's u-blox: cm/s), per axis
  double speed_scale_error = 0.003;  ///< relative CAN speed error left after the scale fit
  double gyro_noise_rad_per_sqrt_s = 1e-3;  ///< angle random walk of the (bias-corrected) heading rate
  double gyro_bias_error_radps = 1e-3;      ///< bias error left after the fit (or its drift within a drive)
  double gyro_scale_error = 0.01;           ///< relative error of the heading rate: phone gyros 0.1-0.2
  /// CAN-to-fix timing error left after a drive's latency fit (noise/drive_calibration.hpp), s:
  /// a displacement over a window is then off along track by it x the speed change. 0: training's model.
  double timing_error_s = 0.0;
  /// Sigma of the jump a receiver's static hold releases when the car pulls away (held fixes repeat
  /// exactly at standstill, then catch up), m; 0: the training receiver has none.
  double hold_release_m = 0.0;
  double standstill_speed_mps = 0.3;  ///< CAN speed below it: the car stands, no course exists
};

// The least noise a car's receiver and gyro have: a fit on centimetre-clean fixes (a reference-grade
// receiver) returns these, not a tiny sigma that makes every detector overconfident. They bound
// every residual's sigma from below; the terms left after fitting a constant (speed scale, gyro
// bias and scale error) have none. Why each: docs/noise-models.md, "Floors".
/// 1e-7 deg fixes carry 3.2 mm of rounding per axis; a moving antenna's carrier-phase multipath a
/// few mm more.
inline constexpr double kPositionWhiteFloorM = 0.005;
/// A reference solution still wanders by about a centimetre over 100 s as the satellites move.
inline constexpr double kPositionWalkFloorM2ps = 1e-6;
/// The same wander as a rate: a centimetre per 100 s.
inline constexpr double kPositionDriftFloorMps = 1e-4;
/// A car-grade MEMS gyro's angle random walk, about 0.2 deg per sqrt(hour).
inline constexpr double kGyroNoiseFloorRadPerSqrtS = 5e-5;

/// `model` with the position and gyro noise raised to at least their floors above.
NoiseModel at_noise_floor(NoiseModel model);

/// `model` with every sigma multiplied by `factor` (the walk's density by factor^2), so every
/// residual sigma below scales by it.
NoiseModel scaled_noise(NoiseModel model, double factor);

/// Variance per axis of the difference of two fixes `span_s` apart: 2 white^2 + walk x span +
/// (drift x span)^2 (the slow part moves at a rate that is constant over a few seconds).
double position_difference_variance_m2(const NoiseModel& model, double span_s);

/// Sigma of GNSS step - CAN speed x scale x dt, m, for one step of `dt_s` at `speed_mps`.
double step_residual_sigma_m(const NoiseModel& model, double speed_mps, double dt_s);

/// Sigma of a GNSS course over `baseline_s` at `speed_mps`, rad: cross-track position noise / (v b).
double course_sigma_rad(const NoiseModel& model, double speed_mps, double baseline_s);

/// Sigma of the integrated heading rate over `window_s` while the car turns by `turn_rad`, rad:
/// angle random walk, bias error x T and scale error x turn.
double yaw_integral_sigma_rad(const NoiseModel& model, double window_s, double turn_rad);

/// Sigma of (GNSS course change - integrated heading rate) over `window_s`, rad, with the two
/// courses taken at `start_speed_mps` and `end_speed_mps` over `baseline_s`.
double heading_residual_sigma_rad(const NoiseModel& model, double start_speed_mps, double end_speed_mps,
                                  double baseline_s, double window_s, double turn_rad);

/// Along- and cross-track sigmas of (GNSS displacement - dead-reckoned displacement) over
/// `window_s` of `distance_m`, aligned with a GNSS course over `baseline_s`, while turning by `turn_rad`
/// and changing speed by `speed_change_mps`.
struct DisplacementSigma {
  double along_m = 0.0;
  double cross_m = 0.0;
};
DisplacementSigma displacement_residual_sigma_m(const NoiseModel& model, double distance_m, double window_s,
                                                double baseline_s, double turn_rad,
                                                double speed_change_mps = 0.0);

}  // namespace gnssguard
