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
#include <cmath>
#include <deque>
#include <optional>
#include <vector>

#include "detection/signals/noise_model.hpp"
#include "geo/enu.hpp"

namespace gnssguard {

struct MonitorThresholds {
  double windowed_nis = 1e300;  ///< alarm when the sum of bounded NIS over the window exceeds it
  double cusum = 1e300;         ///< alarm when any of the four CUSUMs exceeds it (h)
  /// The design they were derived from (monitor_thresholds_for_rate; 0 when given by hand), so a
  /// drive at another fix rate can re-derive them for its own rate (options_for_drive).
  double designed_per_hour = 0.0;
  double designed_fix_rate_hz = 0.0;
};

struct MonitorOptions {
  NoiseModel noise;                      ///< GNSS white noise (R), position walk, gyro noise (Q)
  double initial_speed_scale = 1.0;      ///< training fit; the state tracks it per drive
  double initial_gyro_bias_radps = 0.0;  ///< training fit; the state tracks it per drive
  double initial_heading_sigma_rad = 0.05;
  // Priors of the car's own constants: how much cars differ, not how well the training car was
  // fitted (CAN 1-2 % low by tyre, phone gyros 10-20 % off in scale and 0.1 deg/s in bias). The
  // filter learns this car's values in its first seconds.
  double speed_scale_prior_sigma = 0.03;
  double gyro_bias_prior_sigma_radps = 0.01;
  /// Small on purpose: a scale state learns a wobbling gyro's dilution as scale (docs/noise-models.md);
  /// a phone's 10-20 % is the turn-proportional noise.gyro_scale_error instead.
  double gyro_scale_prior_sigma = 0.05;
  double can_latency_prior_sigma_s = 0.1;  ///< CAN speed's delay against GNSS time ("within 0.1 s")
  /// How far the CAN speed's delay may differ from the learnt constant one while the car accelerates
  /// (wheel-speed filters lag more in hard acceleration): along-track noise of (this x acceleration)
  /// m/s with a correlation of 1 s. 0: the delay is the latency state alone.
  double can_latency_variation_s = 0.1;
  double speed_scale_walk_per_sqrt_s = 2e-4;      ///< how fast the CAN scale may change (tyres, load)
  double gyro_bias_walk_radps_per_sqrt_s = 2e-5;  ///< how fast the gyro bias may change
  double gyro_scale_walk_per_sqrt_s =
      2e-3;  ///< how fast the gyro scale may change (a phone moving in its mount)
  /// The heading rate's wobble: a first-order Gauss-Markov error of this sigma and correlation (a
  /// phone vibrating in its mount; 0 for a car's own IMU). Without it a filter explains a wobbling
  /// gyro by its scale state, learns "the gyro reads nothing" on the straight (the scale state goes
  /// to -1) and then misses every turn. Chosen per drive (gyro_wobble_candidates_radps).
  double gyro_wobble_radps = 0.0;
  double gyro_wobble_correlation_s = 1.0;
  double gyro_scale_correlation_s =
      1.0;  ///< the turn-proportional heading-rate error, as white noise of this correlation
  double gnss_error_rate_correlation_s =
      20.0;  ///< correlation time of the GNSS error's rate (noise.position_drift_mps its sigma)
  double course_baseline_m = 2.0;  ///< the first course (initial heading) is taken over this distance
  /// Before the first course: an alarm when CAN says the car has driven course_baseline_m + this
  /// while the fix has not moved course_baseline_m (a receiver's static hold releases within a metre).
  double unmoved_fix_slack_m = 1.0;
  int nis_window_fixes = 10;   ///< fixes summed in the windowed NIS (dof = 2 x this)
  double cusum_drift_k = 1.0;  ///< CUSUM reference value, in sigmas of the whitened innovation
  // Heavy tails (docs/noise-models.md, "Robust innovations"): single fixes 4-7 sigma off neither
  // kick a CUSUM nor drag the state. Infinity for each gives the plain Gaussian monitor.
  /// Huber clip of each whitened component before the CUSUM, in sigmas; the clipped value is divided
  /// by its standard deviation under N(0, 1), so the increments keep mean 0 and variance 1 (the
  /// designed CUSUM threshold stands).
  double cusum_clip_sigma = 2.5;
  /// Huber weight of the update: an innovation whose Mahalanobis length exceeds this moves the state
  /// as one of this length would.
  double update_clip_sigma = 3.0;
  /// Each whitened component enters the window as min(z^2, this^2): a t4 tail then adds less than a
  /// Gaussian one (docs/noise-models.md), and the window's null stays known (clipped chi-square(1)).
  double window_clip_sigma = 2.5;
  /// A gross error: one fix whose innovation is longer than this (Mahalanobis) alarms on its own, as
  /// the unclipped window did (a replay's or a freeze's first fix is hundreds of sigmas off). Gaussian
  /// fixes reach 10 sigma with probability e^-50: the designed rate is untouched.
  double gross_error_sigma = 10.0;
  // The GNSS noise R learnt from the innovations, slowly and within caps, so that a car with a
  // noisier receiver than the training car's settles, while a spoofer cannot buy noise by spoofing:
  // a scale on the fitted R's sigma, never below 1 nor above noise_scale_cap, with a time constant
  // of noise_adaptation_time_s, frozen while any CUSUM is above half its threshold or the window
  // above its threshold. 0 s: no adaptation (R as fitted).
  double noise_adaptation_time_s = 120.0;
  double noise_scale_cap = 2.0;
  /// A fix identical to the previous one while the car moves is a receiver's held epoch, not a new
  /// measurement: up to this many in a row are skipped (read off the drive: options_for_drive), the
  /// next is checked, so a frozen fake is not.
  int held_fixes_skipped = 0;
  /// Below noise.standstill_speed_mps (CAN) the car cannot turn, so the heading ignores the gyro (a
  /// phone's wobbles by degrees per second); the fixes are only checked, with this much more noise,
  /// and the receiver may release a held fix as a jump of this size when the car pulls away.
  double standstill_position_sigma_m = 0.3;
  int warmup_fixes = 20;  ///< updates after initialisation before any statistic is scored
  // The heading-rate error of this drive's gyro (a phone's wobbles by degrees per second, comma's
  // IMU does not) is chosen per drive by likelihood among these candidates over the first
  // noise_selection_fixes updates while moving (DriveMonitor); the given values (gyro_wobble_radps,
  // noise.gyro_scale_error) are always candidates, and none below them is tried.
  std::vector<double> gyro_wobble_candidates_radps = {0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1};
  std::vector<double> gyro_wobble_correlation_candidates_s = {0.5, 2.0};
  std::vector<double> gyro_scale_error_candidates = {0.1};
  int noise_selection_fixes = 150;
  MonitorThresholds thresholds;

  /// Checks every field: "<field>: expected <range>, got <value>", the field with its manifest key
  /// where it has one (cusum_drift_k: detect.monitor_cusum_drift_k, which the manifest range-checks
  /// first). The fit sets the others, so a bad one is its caller's bug: std::logic_error.
  void validate() const;
};

/// What the monitor says at one fix. Not evaluated (statistics 0, never an alarm; detect records
/// NaN) until the filter has a heading, `warmup_fixes` updates and a full window, and for a fix at
/// the same time as the previous one.
struct MonitorScore {
  bool evaluated = false;
  double nis = 0.0;  ///< this fix's normalised innovation squared (chi-square, 2 dof)
  double log_likelihood =
      0.0;  ///< ln of the innovation's Gaussian density under the filter (0 before the first update)
  Eigen::Vector2d whitened{0, 0};  ///< along- and cross-track innovation, whitened (N(0, I) clean)
  double windowed_nis = 0.0;       ///< sum of nis over the last nis_window_fixes evaluated fixes
  double cusum = 0.0;              ///< the largest of the four one-sided CUSUMs
  double noise_scale = 1.0;        ///< the learnt scale on the fitted GNSS white sigma (>= 1)
  double score =
      0.0;  ///< max(windowed_nis / its threshold, cusum / its threshold, nis / gross_error_sigma^2)
  bool alarm = false;  ///< score > 1
};

class ConsistencyMonitor {
 public:
  /// east m, north m (of the fix: the true position plus the GNSS error), heading rad (clockwise
  /// from north), CAN scale, heading-rate bias rad/s, the GNSS error's east and north rate m/s
  /// (first-order Gauss-Markov: comma's u-blox error moves by centimetres per second, steadily),
  /// the heading rate's relative scale error (turn rate = rate x (1 + it) - bias), and the CAN
  /// speed's latency s (the speed at t is CAN(t) + latency x acceleration), and the heading rate's
  /// wobble rad/s (turn rate = rate x (1 + scale error) - bias - wobble).
  static constexpr int kStates = 10;
  using State = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;

  explicit ConsistencyMonitor(MonitorOptions options);

  /// CAN speed at time t (s, any clock shared with the fixes), m/s. Interpolated linearly between samples.
  void push_speed(double t_s, double can_speed_mps);
  /// Heading rate at time t, rad/s clockwise from north: the gyro's down axis, or
  /// steering_heading_rate_radps.
  void push_heading_rate(double t_s, double heading_rate_radps);
  /// The same with the sample's own error: white, of sigma_radps, independent from sample to
  /// sample, each held over its spacing from the previous heading-rate sample, so over a fix interval
  /// the heading gains the sum of (sigma x spacing)^2 on top of the process noise (a fused rate's
  /// sigma). The two-argument form is sigma 0.
  void push_heading_rate(double t_s, double heading_rate_radps, double sigma_radps);
  /// A GNSS fix at time t: propagates the filter to t with the samples so far, updates it, scores the fix.
  MonitorScore push_fix(double t_s, double lat_deg, double lon_deg);

  /// Scores from the `updates`-th update after this one on (a bank holds its candidates back so).
  void start_scoring_after(int updates) { options_.warmup_fixes = updates_ + updates; }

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
    double value_from(double t_s) const;  // of the first sample at or after t (the last one past the end)
    double next_time_after(double t_s) const;
    void drop_before(double t_s);
  };

  void propagate_to(double t_s);
  bool try_initialise(double t_s, const Eigen::Vector2d& en);
  MonitorScore update(const Eigen::Vector2d& en);

  MonitorOptions options_;
  std::optional<EnuFrame> frame_;
  Signal speed_, rate_;
  Signal rate_noise_;  // per heading-rate sample: sigma^2 x its spacing (rad^2/s); empty when none given
  bool has_rate_noise_ = false;
  State state_ = State::Zero();
  Covariance covariance_ = Covariance::Zero();
  bool initialised_ = false;
  double time_s_ = 0.0;
  bool was_standing_ = false;
  Eigen::Vector2d first_en_{0, 0};
  double uninitialised_distance_m_ = 0.0;  // CAN distance driven since the first fix, before the first course
  int updates_ = 0;
  std::vector<double> nis_ring_;
  int ring_at_ = 0, ring_count_ = 0;
  std::array<double, 4> cusum_{0, 0, 0, 0};
  double cusum_clip_sd_ = 1.0;        // sd of the clipped N(0, 1) component
  double window_clip_mean_ = 1.0;     // mean of min(z^2, c^2) on N(0, 1)
  double log_noise_var_scale_ = 0.0;  // ln of the learnt scale on R (0 .. 2 ln cap)
  bool statistics_high_ = false;      // a statistic above its freeze level at the last scored fix
  double last_update_s_ = 0.0;
  double last_lat_deg_ = NAN, last_lon_deg_ = NAN;
  int held_in_row_ = 0;
};

/// One step of a one-sided CUSUM on a Huber-clipped whitened component: max(0, s + clip(z, c) / sd - k),
/// sd = clipped_normal_sd(c), so the increments have mean -k and variance 1 on N(0, 1) components.
inline double clipped_cusum_step(double s, double z, double clip_sigma, double clipped_sd, double drift_k) {
  const double clipped = z < -clip_sigma ? -clip_sigma : (z > clip_sigma ? clip_sigma : z);
  const double next = s + clipped / clipped_sd - drift_k;
  return next > 0.0 ? next : 0.0;
}
/// Standard deviation of min(max(z, -c), c) for z ~ N(0, 1) (1 for c = infinity).
double clipped_normal_sd(double clip_sigma);
/// Mean of min(z^2, c^2) for z ~ N(0, 1) (1 for c = infinity).
double clipped_chi_square1_mean(double clip_sigma);

}  // namespace gnssguard
