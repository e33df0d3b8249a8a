// The classical INS/odometry consistency monitor (Tanil, Khanafseh, Joerger and Pervan, IEEE TAES
// 2018; Kujur, Khanafseh and Pervan, NAVIGATION 2024): an extended Kalman filter dead-reckons the
// car from CAN speed and the heading rate (gyro, or the bicycle model from steering) and is updated
// by every GNSS fix; a spoofer has to keep the fixes consistent with the car's own sensors, and the
// innovations say when they are not. Two statistics: the normalised innovation squared summed over
// a window of fixes (chi-square with 2 x fixes degrees of freedom when the model holds) and
// one-sided CUSUMs of the whitened along- and cross-track innovations (Page 1954) for slow drifts.
// Streaming: push samples as they come, read the score at each fix. Derivation: docs/noise-models.md.
#pragma once

#include <Eigen/Core>

#include <array>
#include <deque>
#include <optional>
#include <vector>

#include "geo/enu.hpp"
#include "noise/noise_model.hpp"

namespace gnssguard {

struct MonitorThresholds {
  double windowed_nis = 1e300;  ///< alarm when the sum of NIS over the window exceeds it
  double cusum = 1e300;         ///< alarm when any of the four CUSUMs exceeds it (h)
};

struct MonitorOptions {
  NoiseModel noise;                         ///< GNSS white noise (R), position walk, gyro noise (Q)
  double initial_speed_scale = 1.0;         ///< training fit; the state tracks it per drive
  double initial_gyro_bias_radps = 0.0;     ///< training fit; the state tracks it per drive
  double initial_heading_sigma_rad = 0.05;
  double speed_scale_walk_per_sqrt_s = 2e-4;     ///< how fast the CAN scale may change (tyres, load)
  double gyro_bias_walk_radps_per_sqrt_s = 2e-5; ///< how fast the gyro bias may change
  double gyro_scale_correlation_s = 1.0;    ///< the turn-proportional heading-rate error, as white noise of this correlation
  double gnss_error_rate_correlation_s = 20.0;  ///< correlation time of the GNSS error's rate (noise.position_drift_mps its sigma)
  double course_baseline_m = 2.0;           ///< the first course (initial heading) is taken over this distance
  int nis_window_fixes = 10;                ///< fixes summed in the windowed NIS (dof = 2 x this)
  double cusum_drift_k = 0.5;               ///< CUSUM reference value, in sigmas of the whitened innovation
  int warmup_fixes = 20;                    ///< updates after initialisation before any statistic is scored
  MonitorThresholds thresholds;
};

/// What the monitor says at one fix. Not evaluated (statistics 0, never an alarm; detect records
/// NaN) until the filter has a heading, `warmup_fixes` updates and a full window, and for a fix at
/// the same time as the previous one.
struct MonitorScore {
  bool evaluated = false;
  double nis = 0.0;                  ///< this fix's normalised innovation squared (chi-square, 2 dof)
  Eigen::Vector2d whitened{0, 0};    ///< along- and cross-track innovation, whitened (N(0, I) clean)
  double windowed_nis = 0.0;         ///< sum of nis over the last nis_window_fixes evaluated fixes
  double cusum = 0.0;                ///< the largest of the four one-sided CUSUMs
  double score = 0.0;                ///< max(windowed_nis / its threshold, cusum / its threshold)
  bool alarm = false;                ///< score > 1
};

class ConsistencyMonitor {
 public:
  /// east m, north m (of the fix: the true position plus the GNSS error), heading rad (clockwise
  /// from north), CAN scale, heading-rate bias rad/s, and the GNSS error's east and north rate m/s
  /// (first-order Gauss-Markov: comma's u-blox error moves by centimetres per second, steadily).
  static constexpr int kStates = 7;
  using State = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;

  explicit ConsistencyMonitor(MonitorOptions options);

  /// CAN speed at time t (s, any clock shared with the fixes), m/s. Interpolated linearly between samples.
  void push_speed(double t_s, double can_speed_mps);
  /// Heading rate at time t, rad/s clockwise from north: the gyro's down axis, or steering_heading_rate_radps.
  void push_heading_rate(double t_s, double heading_rate_radps);
  /// A GNSS fix at time t: propagates the filter to t with the samples so far, updates it, scores the fix.
  MonitorScore push_fix(double t_s, double lat_deg, double lon_deg);

  const State& state() const { return state_; }
  const Covariance& covariance() const { return covariance_; }
  bool initialised() const { return initialised_; }

 private:
  struct Sample {
    double t_s, value;
  };
  struct Signal {
    std::deque<Sample> samples;  // the first is the anchor at or before the filter time
    void push(double t_s, double value, double now_s);
    double at(double t_s) const;
    double next_time_after(double t_s) const;
    void drop_before(double t_s);
  };

  void propagate_to(double t_s);
  void propagate_step(double h_s, double speed_mps, double rate_radps);
  bool try_initialise(double t_s, const Eigen::Vector2d& en);
  MonitorScore update(const Eigen::Vector2d& en);

  MonitorOptions options_;
  std::optional<EnuFrame> frame_;
  Signal speed_, rate_;
  State state_ = State::Zero();
  Covariance covariance_ = Covariance::Zero();
  bool initialised_ = false;
  double time_s_ = 0.0;
  Eigen::Vector2d first_en_{0, 0};
  int updates_ = 0;
  std::vector<double> nis_ring_;
  int ring_at_ = 0, ring_count_ = 0;
  std::array<double, 4> cusum_{0, 0, 0, 0};
};

}  // namespace gnssguard
