// gnssguard's public API: the streaming consistency monitor. An extended Kalman filter dead-reckons
// the car from CAN speed and the heading rate and is updated by every GNSS fix; a spoofer has to
// keep the fixes consistent with the car's own sensors, and the innovations say when they are not.
// Push samples as they come (one clock shared by all three streams, seconds), read the score at each
// fix. The first noise_selection_fixes updates choose the drive's heading-rate noise among
// candidates (a phone's gyro is far noisier than a car's IMU); docs/noise-models.md derives it all.
// Value types and the standard library only; errors are std::runtime_error (a bad file) or
// std::logic_error (an option out of its range), whose message names the setting or file at fault.
#pragma once

#include <memory>
#include <vector>

namespace gnssguard::api {

/// Sensor noise (1 sigma): GNSS position error = a white part + a slowly varying part.
struct NoiseModel {
  NoiseModel();  ///< the library's defaults

  double position_white_m;           ///< white part of each fix's error, per axis
  double position_walk_m2ps;         ///< random-walk density of the slow part, m^2/s per axis
  double position_drift_mps;         ///< rate of change of the slow part, per axis
  double speed_scale_error;          ///< relative CAN speed error left after the scale fit
  double gyro_noise_rad_per_sqrt_s;  ///< angle random walk of the heading rate
  double gyro_bias_error_radps;      ///< bias error left after the fit
  double gyro_scale_error;           ///< relative error of the heading rate
  double timing_error_s;             ///< CAN-to-fix timing error left after a latency fit
  double hold_release_m;             ///< jump a receiver's static hold releases when the car pulls away
  double standstill_speed_mps;       ///< CAN speed below it: the car stands
};

struct MonitorThresholds {
  double windowed_nis = 1e300;  ///< alarm when the sum of NIS over the window exceeds it
  double cusum = 1e300;         ///< alarm when any of the four one-sided CUSUMs exceeds it
};

/// Every setting of the monitor; a default-constructed value holds the library's defaults.
struct MonitorOptions {
  MonitorOptions();

  NoiseModel noise;
  double initial_speed_scale;      ///< CAN speed x scale = true speed, the training fit
  double initial_gyro_bias_radps;  ///< the training fit; the filter tracks it per drive
  double initial_heading_sigma_rad;
  double speed_scale_prior_sigma;  ///< how much cars differ in CAN scale
  double gyro_bias_prior_sigma_radps;
  double gyro_scale_prior_sigma;
  double can_latency_prior_sigma_s;  ///< CAN speed's delay against GNSS time
  double speed_scale_walk_per_sqrt_s;
  double gyro_bias_walk_radps_per_sqrt_s;
  double gyro_scale_walk_per_sqrt_s;
  double gyro_wobble_radps;  ///< first-order Gauss-Markov heading-rate error (a phone in its mount)
  double gyro_wobble_correlation_s;
  double gyro_scale_correlation_s;
  double gnss_error_rate_correlation_s;
  double course_baseline_m;  ///< the first course is taken over this distance
  double unmoved_fix_slack_m;
  int nis_window_fixes;  ///< fixes summed in the windowed NIS (chi-square, 2 x this dof)
  double cusum_drift_k;  ///< CUSUM reference value, in sigmas
  double standstill_position_sigma_m;
  int warmup_fixes;  ///< updates after initialisation before any fix is scored
  std::vector<double> gyro_wobble_candidates_radps;  ///< the per-drive noise choice's candidates
  std::vector<double> gyro_wobble_correlation_candidates_s;
  std::vector<double> gyro_scale_error_candidates;
  int noise_selection_fixes;  ///< moving updates the noise choice takes
  MonitorThresholds thresholds;
};

/// Thresholds for a designed false-alarm rate (> 0, per hour) at `fix_rate_hz` (> 0) fixes per
/// second, from the statistics' null distributions alone (no clean data needed).
MonitorThresholds monitor_thresholds_for_rate(const MonitorOptions& options, double false_alarms_per_hour,
                                              double fix_rate_hz);

/// What the monitor says at one fix. Not evaluated (statistics 0, no alarm) until the filter has a
/// heading, warmup_fixes updates and a full window.
struct MonitorScore {
  bool evaluated = false;
  double nis = 0.0;             ///< this fix's normalised innovation squared (chi-square, 2 dof)
  double log_likelihood = 0.0;  ///< ln of the innovation's density under the filter
  double whitened_along = 0.0;  ///< along-track innovation, whitened (N(0, 1) on a clean drive)
  double whitened_cross = 0.0;  ///< cross-track innovation, whitened
  double windowed_nis = 0.0;    ///< sum of nis over the last nis_window_fixes evaluated fixes
  double cusum = 0.0;           ///< the largest of the four one-sided CUSUMs
  double score = 0.0;           ///< max(windowed_nis / its threshold, cusum / its threshold)
  bool alarm = false;           ///< score > 1
};

/// The monitor of one drive, fed sample by sample. Movable, not copyable.
class StreamingMonitor {
 public:
  explicit StreamingMonitor(const MonitorOptions& options);
  ~StreamingMonitor();
  StreamingMonitor(StreamingMonitor&&) noexcept;
  StreamingMonitor& operator=(StreamingMonitor&&) noexcept;

  /// CAN speed at time t, m/s (interpolated linearly between samples).
  void push_speed(double t_s, double can_speed_mps);
  /// Heading rate at time t, rad/s clockwise from north (the gyro's down axis).
  void push_heading_rate(double t_s, double heading_rate_radps);
  /// A GNSS fix at time t: propagates the filter with the samples so far, updates and scores it.
  MonitorScore push_fix(double t_s, double lat_deg, double lon_deg);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace gnssguard::api
