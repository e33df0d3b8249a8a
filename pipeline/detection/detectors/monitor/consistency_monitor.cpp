// The consistency monitor's filter: propagation on CAN speed and heading rate, update on each fix.
#include "detection/detectors/monitor/consistency_monitor.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "core/error.hpp"

namespace gnssguard {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
enum StateIndex {
  kEast = 0,
  kNorth = 1,
  kHeading = 2,
  kScale = 3,
  kBias = 4,
  kErrorRateEast = 5,
  kErrorRateNorth = 6,
  kGyroScale = 7,
  kLatency = 8,
  kWobble = 9
};
constexpr double kLogTwoPi = 1.8378770664093453;

/// What one propagation step moves by: the turn over it, the distance driven along its mid
/// heading, and the decays of the Gauss-Markov states over it.
struct StepMotion {
  bool standing = false;  ///< below the standstill speed the car cannot turn: the gyro is ignored
  double turn_rate = 0.0, distance = 0.0;
  double sin_mid = 0.0, cos_mid = 0.0;  ///< of the heading at the step's middle
  double decay = 1.0;                   ///< of the GNSS error's rate
  double wobble_decay = 1.0;            ///< of the heading rate's wobble
};

StepMotion step_motion(const ConsistencyMonitor::State& x, const MonitorOptions& options, double h_s,
                       double speed_mps, double accel_mps2, double rate_radps) {
  StepMotion motion;
  motion.standing = speed_mps < options.noise.standstill_speed_mps;
  motion.turn_rate = motion.standing ? 0.0 : rate_radps * (1.0 + x[kGyroScale]) - x[kBias] - x[kWobble];
  const double mid = x[kHeading] + 0.5 * h_s * motion.turn_rate;
  motion.distance = x[kScale] * (speed_mps + x[kLatency] * accel_mps2) * h_s;
  motion.sin_mid = std::sin(mid);
  motion.cos_mid = std::cos(mid);
  motion.decay = std::exp(-h_s / options.gnss_error_rate_correlation_s);
  motion.wobble_decay = std::exp(-h_s / options.gyro_wobble_correlation_s);
  return motion;
}

/// P <- F P F' with the step's Jacobian F. F = I but for the rows of east, north and heading,
/// which mix in other states, and the decays of the Gauss-Markov states; applied row- then
/// column-wise on those alone it takes a fifth of the dense product's multiply-adds (half the
/// monitor's time per fix, bench_monitor). `x` is the propagated state (its scale and latency,
/// which the step leaves unchanged, enter F).
void propagate_covariance(ConsistencyMonitor::Covariance& covariance, const ConsistencyMonitor::State& x,
                          const StepMotion& motion, double h_s, double speed_mps, double accel_mps2,
                          double rate_radps) {
  struct Term {
    int row, col;
    double value;
  };
  const double distance = motion.distance, sin_mid = motion.sin_mid, cos_mid = motion.cos_mid;
  const double speed_term = (speed_mps + x[kLatency] * accel_mps2) * h_s;
  const double latency_term = x[kScale] * accel_mps2 * h_s;
  const double bias_east = motion.standing ? 0.0 : -0.5 * h_s * distance * cos_mid;
  const double bias_north = motion.standing ? 0.0 : 0.5 * h_s * distance * sin_mid;
  const double turn_h = motion.standing ? 0.0 : h_s;
  const std::array<Term, 20> terms{{{kEast, kHeading, distance * cos_mid},
                                    {kEast, kScale, speed_term * sin_mid},
                                    {kEast, kLatency, latency_term * sin_mid},
                                    {kEast, kBias, bias_east},
                                    {kEast, kGyroScale, -bias_east * rate_radps},
                                    {kEast, kWobble, bias_east},
                                    {kEast, kErrorRateEast, h_s},
                                    {kNorth, kHeading, -distance * sin_mid},
                                    {kNorth, kScale, speed_term * cos_mid},
                                    {kNorth, kLatency, latency_term * cos_mid},
                                    {kNorth, kBias, bias_north},
                                    {kNorth, kGyroScale, -bias_north * rate_radps},
                                    {kNorth, kWobble, bias_north},
                                    {kNorth, kErrorRateNorth, h_s},
                                    {kHeading, kBias, -turn_h},
                                    {kHeading, kGyroScale, turn_h * rate_radps},
                                    {kHeading, kWobble, -turn_h},
                                    {kErrorRateEast, kErrorRateEast, motion.decay - 1.0},
                                    {kErrorRateNorth, kErrorRateNorth, motion.decay - 1.0},
                                    {kWobble, kWobble, motion.wobble_decay - 1.0}}};
  const ConsistencyMonitor::Covariance before_rows = covariance;
  for (const Term& t : terms) covariance.row(t.row) += t.value * before_rows.row(t.col);
  const ConsistencyMonitor::Covariance before_cols = covariance;
  for (const Term& t : terms) covariance.col(t.row) += t.value * before_cols.col(t.col);
}

/// P <- P + Q for one interval h: the position walk, the heading rate's noise over the time moved
/// (none standing; `rate_sq_time` = the integral of the rate squared over it, `sample_noise_rad2` the
/// samples' own white noise), the random walks of the car's constants and the stationary
/// Gauss-Markov states' inflow.
void add_process_noise(ConsistencyMonitor::Covariance& covariance, const MonitorOptions& options,
                       const StepMotion& motion, double h_s, double moving_s, double rate_sq_time,
                       double sample_noise_rad2, double accel_mps2) {
  const NoiseModel& noise = options.noise;
  // The CAN delay's variation: a speed error of variation x acceleration along the heading.
  constexpr double kLatencyVariationCorrelationS = 1.0;
  const double speed_error = options.can_latency_variation_s * accel_mps2;
  const double along_var = speed_error * speed_error * kLatencyVariationCorrelationS * h_s;
  covariance(kEast, kEast) += along_var * motion.sin_mid * motion.sin_mid;
  covariance(kNorth, kNorth) += along_var * motion.cos_mid * motion.cos_mid;
  covariance(kEast, kNorth) += along_var * motion.sin_mid * motion.cos_mid;
  covariance(kNorth, kEast) += along_var * motion.sin_mid * motion.cos_mid;
  const double scale_error = noise.gyro_scale_error;
  covariance(kEast, kEast) += noise.position_walk_m2ps * h_s;
  covariance(kNorth, kNorth) += noise.position_walk_m2ps * h_s;
  const double gyro_noise = noise.gyro_noise_rad_per_sqrt_s;
  covariance(kHeading, kHeading) +=
      moving_s * gyro_noise * gyro_noise +
      scale_error * scale_error * rate_sq_time * options.gyro_scale_correlation_s + sample_noise_rad2;
  const double scale_walk = options.speed_scale_walk_per_sqrt_s;
  const double bias_walk = options.gyro_bias_walk_radps_per_sqrt_s;
  const double gyro_scale_walk = options.gyro_scale_walk_per_sqrt_s, wobble = options.gyro_wobble_radps;
  covariance(kScale, kScale) += scale_walk * scale_walk * h_s;
  covariance(kBias, kBias) += bias_walk * bias_walk * h_s;
  covariance(kGyroScale, kGyroScale) += gyro_scale_walk * gyro_scale_walk * h_s;
  covariance(kWobble, kWobble) += wobble * wobble * (1.0 - motion.wobble_decay * motion.wobble_decay);
  // Stationary Gauss-Markov: what the decay takes out of the GNSS error's rate flows back in.
  const double drift = noise.position_drift_mps;
  const double rate_var = drift * drift * (1.0 - motion.decay * motion.decay);
  covariance(kErrorRateEast, kErrorRateEast) += rate_var;
  covariance(kErrorRateNorth, kErrorRateNorth) += rate_var;
}

double standard_normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

void ConsistencyMonitor::Signal::push(double t_s, double value, double now_s) {
  if (!samples.empty() && t_s < samples.back().t_s) {
    throw DataError(
        "", "monitor samples",
        fmt::format("expected samples in time order, got t = {} s after {} s", t_s, samples.back().t_s));
  }
  if (!samples.empty() && t_s == samples.back().t_s) {
    samples.back().value = value;
  } else {
    samples.push_back({t_s, value});
  }
  drop_before(now_s);
}

double ConsistencyMonitor::Signal::at(double t_s) const {
  if (samples.empty()) return 0.0;  // nothing measured yet: the car is taken to stand and not turn
  const auto after = std::lower_bound(samples.begin(), samples.end(), t_s,
                                      [](const Sample& s, double t) { return s.t_s < t; });
  if (after == samples.begin()) return samples.front().value;
  if (after == samples.end()) return samples.back().value;  // held until the next sample
  const Sample& before = *(after - 1);
  const double w = (t_s - before.t_s) / (after->t_s - before.t_s);
  return before.value + w * (after->value - before.value);
}

double ConsistencyMonitor::Signal::value_from(double t_s) const {
  if (samples.empty()) return 0.0;
  const auto at_or_after = std::lower_bound(samples.begin(), samples.end(), t_s,
                                            [](const Sample& s, double t) { return s.t_s < t; });
  return at_or_after == samples.end() ? samples.back().value : at_or_after->value;
}

double ConsistencyMonitor::Signal::next_time_after(double t_s) const {
  for (const Sample& s : samples) {
    if (s.t_s > t_s) return s.t_s;
  }
  return kInfinity;
}

void ConsistencyMonitor::Signal::drop_before(double t_s) {
  while (samples.size() >= 2 && samples[1].t_s <= t_s) samples.pop_front();  // keep one anchor at or before t
}

void MonitorOptions::validate() const {
  const auto check = [](bool holds, std::string_view field, std::string_view expected, double got) {
    if (!holds)
      throw std::logic_error(fmt::format("MonitorOptions::{}: expected {}, got {}", field, expected, got));
  };
  const auto each = [&](const std::vector<double>& values, std::string_view field, bool positive) {
    for (double value : values)
      check(positive ? value > 0.0 : value >= 0.0, field, positive ? "> 0" : ">= 0", value);
  };
  check(initial_speed_scale > 0.0, "initial_speed_scale", "> 0", initial_speed_scale);
  check(std::isfinite(initial_gyro_bias_radps), "initial_gyro_bias_radps", "a finite rate",
        initial_gyro_bias_radps);
  check(initial_heading_sigma_rad >= 0.0, "initial_heading_sigma_rad", ">= 0", initial_heading_sigma_rad);
  check(speed_scale_prior_sigma >= 0.0, "speed_scale_prior_sigma", ">= 0", speed_scale_prior_sigma);
  check(gyro_bias_prior_sigma_radps >= 0.0, "gyro_bias_prior_sigma_radps", ">= 0",
        gyro_bias_prior_sigma_radps);
  check(gyro_scale_prior_sigma >= 0.0, "gyro_scale_prior_sigma", ">= 0", gyro_scale_prior_sigma);
  check(can_latency_prior_sigma_s >= 0.0, "can_latency_prior_sigma_s", ">= 0", can_latency_prior_sigma_s);
  check(can_latency_variation_s >= 0.0, "can_latency_variation_s", ">= 0", can_latency_variation_s);
  check(speed_scale_walk_per_sqrt_s >= 0.0, "speed_scale_walk_per_sqrt_s", ">= 0",
        speed_scale_walk_per_sqrt_s);
  check(gyro_bias_walk_radps_per_sqrt_s >= 0.0, "gyro_bias_walk_radps_per_sqrt_s", ">= 0",
        gyro_bias_walk_radps_per_sqrt_s);
  check(gyro_scale_walk_per_sqrt_s >= 0.0, "gyro_scale_walk_per_sqrt_s", ">= 0", gyro_scale_walk_per_sqrt_s);
  check(gyro_wobble_radps >= 0.0, "gyro_wobble_radps", ">= 0", gyro_wobble_radps);
  check(gyro_wobble_correlation_s > 0.0, "gyro_wobble_correlation_s", "> 0", gyro_wobble_correlation_s);
  check(gyro_scale_correlation_s > 0.0, "gyro_scale_correlation_s", "> 0", gyro_scale_correlation_s);
  check(gnss_error_rate_correlation_s > 0.0, "gnss_error_rate_correlation_s", "> 0",
        gnss_error_rate_correlation_s);
  check(course_baseline_m > 0.0, "course_baseline_m", "> 0", course_baseline_m);
  check(unmoved_fix_slack_m >= 0.0, "unmoved_fix_slack_m", ">= 0", unmoved_fix_slack_m);
  check(nis_window_fixes >= 1, "nis_window_fixes", ">= 1", nis_window_fixes);
  check(cusum_drift_k > 0.0, "cusum_drift_k (detect.monitor_cusum_drift_k)", "> 0", cusum_drift_k);
  check(standstill_position_sigma_m >= 0.0, "standstill_position_sigma_m", ">= 0",
        standstill_position_sigma_m);
  check(warmup_fixes >= 0, "warmup_fixes", ">= 0", warmup_fixes);
  check(cusum_clip_sigma > 0.0, "cusum_clip_sigma", "> 0", cusum_clip_sigma);
  check(update_clip_sigma > 0.0, "update_clip_sigma", "> 0", update_clip_sigma);
  check(gross_error_sigma > 0.0, "gross_error_sigma", "> 0", gross_error_sigma);
  check(window_clip_sigma > 0.0, "window_clip_sigma", "> 0", window_clip_sigma);
  check(noise_adaptation_time_s >= 0.0, "noise_adaptation_time_s", ">= 0", noise_adaptation_time_s);
  check(noise_scale_cap >= 1.0, "noise_scale_cap", ">= 1", noise_scale_cap);
  check(held_fixes_skipped >= 0, "held_fixes_skipped", ">= 0", held_fixes_skipped);
  each(gyro_wobble_candidates_radps, "gyro_wobble_candidates_radps", false);
  each(gyro_wobble_correlation_candidates_s, "gyro_wobble_correlation_candidates_s", true);
  each(gyro_scale_error_candidates, "gyro_scale_error_candidates", false);
  check(noise_selection_fixes >= 0, "noise_selection_fixes", ">= 0", noise_selection_fixes);
  check(thresholds.windowed_nis > 0.0, "thresholds.windowed_nis", "> 0", thresholds.windowed_nis);
  check(thresholds.cusum > 0.0, "thresholds.cusum", "> 0", thresholds.cusum);
}

ConsistencyMonitor::ConsistencyMonitor(MonitorOptions options) : options_(std::move(options)) {
  options_.validate();
  nis_ring_.assign(static_cast<std::size_t>(options_.nis_window_fixes), 0.0);
  cusum_clip_sd_ = clipped_normal_sd(options_.cusum_clip_sigma);
  window_clip_mean_ = clipped_chi_square1_mean(options_.window_clip_sigma);
}

double clipped_normal_sd(double clip_sigma) {
  if (!std::isfinite(clip_sigma)) return 1.0;
  const double c = clip_sigma, density = std::exp(-0.5 * c * c) / std::sqrt(2.0 * M_PI);
  const double tail = 1.0 - standard_normal_cdf(c);
  return std::sqrt((1.0 - 2.0 * tail) - 2.0 * c * density + 2.0 * c * c * tail);  // = E[min(z^2, c^2)]
}

double clipped_chi_square1_mean(double clip_sigma) {
  if (!std::isfinite(clip_sigma)) return 1.0;
  const double c = clip_sigma, density = std::exp(-0.5 * c * c) / std::sqrt(2.0 * M_PI);
  const double tail = 1.0 - standard_normal_cdf(c);
  return (1.0 - 2.0 * tail) - 2.0 * c * density + 2.0 * c * c * tail;
}

void ConsistencyMonitor::push_speed(double t_s, double can_speed_mps) {
  speed_.push(t_s, can_speed_mps, time_s_);
}

void ConsistencyMonitor::push_heading_rate(double t_s, double heading_rate_radps) {
  if (has_rate_noise_) {
    push_heading_rate(t_s, heading_rate_radps, 0.0);
    return;
  }
  rate_.push(t_s, heading_rate_radps, time_s_);
}

void ConsistencyMonitor::push_heading_rate(double t_s, double heading_rate_radps, double sigma_radps) {
  if (!(sigma_radps >= 0.0)) {
    throw DataError("", "monitor samples",
                    fmt::format("expected a heading-rate sigma >= 0, got {} at t = {} s", sigma_radps, t_s));
  }
  // The spacing from the previous heading-rate sample is the time this one is held over.
  const double spacing_s = rate_.samples.empty() ? 0.0 : std::max(0.0, t_s - rate_.samples.back().t_s);
  rate_.push(t_s, heading_rate_radps, time_s_);
  if (!has_rate_noise_ && (sigma_radps == 0.0)) return;  // still the two-argument monitor
  if (!has_rate_noise_) {                                // the first sigma: earlier samples had none
    has_rate_noise_ = true;
    for (const Sample& sample : rate_.samples) rate_noise_.samples.push_back({sample.t_s, 0.0});
  }
  rate_noise_.push(t_s, sigma_radps * sigma_radps * spacing_s, time_s_);
}

void ConsistencyMonitor::propagate_to(double t_s) {
  // The state is integrated sample by sample (trapezoid between samples); the covariance once per
  // fix interval, with the interval's mean inputs, which is what the Jacobian needs at 10 Hz fixes
  // and a tenth of the cost with ten samples of each source per fix (docs/noise-models.md).
  if (initialised_ && time_s_ < t_s) {
    const double start_s = time_s_;
    const State before = state_;
    double distance_speed = 0.0, rate_time = 0.0, rate_sq_time = 0.0, moving_s = 0.0, sample_noise = 0.0;
    // Per sample only the position, heading and their sines move: the sines by small rotations from
    // the interval's start, the Gauss-Markov states held over the interval and decayed at its end
    // (a tenth of a second against correlations of 0.5 s and more).
    double sin_h = std::sin(state_[kHeading]), cos_h = std::cos(state_[kHeading]);
    const auto rotate = [](double& sin_a, double& cos_a, double d) {
      const double d2 = d * d, sin_d = d * (1.0 - d2 / 6.0), cos_d = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0);
      const double s = sin_a * cos_d + cos_a * sin_d;
      cos_a = cos_a * cos_d - sin_a * sin_d;
      sin_a = s;
    };
    const double turn_offset = -state_[kBias] - state_[kWobble], turn_gain = 1.0 + state_[kGyroScale];
    const double distance_gain = state_[kScale], latency = state_[kLatency];
    const double standstill = options_.noise.standstill_speed_mps;
    while (time_s_ < t_s) {
      const double next = std::min({t_s, speed_.next_time_after(time_s_), rate_.next_time_after(time_s_)});
      const double h = next - time_s_;
      const double speed_before = speed_.at(time_s_), speed_after = speed_.at(next);
      const double speed = 0.5 * (speed_before + speed_after);
      const double rate = 0.5 * (rate_.at(time_s_) + rate_.at(next));
      const bool standing = speed < standstill;
      const double turn = standing ? 0.0 : rate * turn_gain + turn_offset;
      const double distance = distance_gain * (speed + latency * (speed_after - speed_before) / h) * h;
      rotate(sin_h, cos_h, 0.5 * h * turn);
      state_[kEast] += distance * sin_h + h * state_[kErrorRateEast];
      state_[kNorth] += distance * cos_h + h * state_[kErrorRateNorth];
      rotate(sin_h, cos_h, 0.5 * h * turn);
      state_[kHeading] += h * turn;
      distance_speed += speed * h;
      if (!standing) {
        moving_s += h;
        rate_time += rate * h;
        rate_sq_time += rate * rate * h;
        if (has_rate_noise_) sample_noise += rate_noise_.value_from(next) * h;
      }
      time_s_ = next;
    }
    const double interval = t_s - start_s;
    const double mean_speed = distance_speed / interval;
    const double mean_accel = (speed_.at(t_s) - speed_.at(start_s)) / interval;
    const double mean_rate = moving_s > 0.0 ? rate_time / moving_s : 0.0;
    const StepMotion motion = step_motion(before, options_, interval, mean_speed, mean_accel, mean_rate);
    state_[kErrorRateEast] *= motion.decay;
    state_[kErrorRateNorth] *= motion.decay;
    state_[kWobble] *= motion.wobble_decay;
    propagate_covariance(covariance_, state_, motion, interval, mean_speed, mean_accel, mean_rate);
    add_process_noise(covariance_, options_, motion, interval, motion.standing ? 0.0 : moving_s,
                      motion.standing ? 0.0 : rate_sq_time, motion.standing ? 0.0 : sample_noise, mean_accel);
  }
  time_s_ = std::max(time_s_, t_s);
  speed_.drop_before(time_s_);
  rate_.drop_before(time_s_);
  if (has_rate_noise_) rate_noise_.drop_before(time_s_);
}

bool ConsistencyMonitor::try_initialise(double t_s, const Eigen::Vector2d& en) {
  const Eigen::Vector2d moved = en - first_en_;
  if (moved.norm() < options_.course_baseline_m) return false;  // standing or barely moving: no course yet
  const NoiseModel& noise = options_.noise;
  state_ << en.x(), en.y(), std::atan2(moved.x(), moved.y()), options_.initial_speed_scale,
      options_.initial_gyro_bias_radps, 0.0, 0.0, 0.0, 0.0, 0.0;
  const double position_var = noise.position_white_m * noise.position_white_m;
  covariance_.setZero();
  covariance_.diagonal() << position_var, position_var,
      options_.initial_heading_sigma_rad * options_.initial_heading_sigma_rad,
      options_.speed_scale_prior_sigma * options_.speed_scale_prior_sigma,
      options_.gyro_bias_prior_sigma_radps * options_.gyro_bias_prior_sigma_radps,
      noise.position_drift_mps * noise.position_drift_mps,
      noise.position_drift_mps * noise.position_drift_mps,
      options_.gyro_scale_prior_sigma * options_.gyro_scale_prior_sigma,
      options_.can_latency_prior_sigma_s * options_.can_latency_prior_sigma_s,
      options_.gyro_wobble_radps * options_.gyro_wobble_radps;
  initialised_ = true;
  time_s_ = last_update_s_ = t_s;
  return true;
}

MonitorScore ConsistencyMonitor::update(const Eigen::Vector2d& en) {
  // Standing, the fix is held or wanders with the receiver's error, and tells nothing the model can
  // use: it is only checked (against the hold's noise too), and the filter coasts. Pulling away, the
  // receiver releases its held fix as a jump: the position uncertainty takes the hold's noise once.
  const bool standing = speed_.at(time_s_) < options_.noise.standstill_speed_mps;
  const double hold_var = options_.standstill_position_sigma_m * options_.standstill_position_sigma_m;
  if (was_standing_ && !standing) covariance_.topLeftCorner<2, 2>() += hold_var * Eigen::Matrix2d::Identity();
  was_standing_ = standing;
  const double noise_var_scale = std::exp(log_noise_var_scale_);
  const double r = noise_var_scale * options_.noise.position_white_m * options_.noise.position_white_m +
                   (standing ? hold_var : 0.0);
  const Eigen::Vector2d innovation = en - state_.head<2>();
  const Eigen::Matrix2d s = covariance_.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, kStates, 2> gain = covariance_.leftCols<2>() * s.inverse();
  // Along/cross-track frame of the predicted heading, whitened by the Cholesky factor of S there.
  const double sin_h = std::sin(state_[kHeading]), cos_h = std::cos(state_[kHeading]);
  Eigen::Matrix2d rotation;
  rotation << sin_h, cos_h, cos_h, -sin_h;
  const Eigen::Vector2d v = rotation * innovation;
  const Eigen::Matrix2d sr = rotation * s * rotation.transpose();
  const double l00 = std::sqrt(sr(0, 0)), l10 = sr(1, 0) / l00, l11 = std::sqrt(sr(1, 1) - l10 * l10);
  MonitorScore score;
  score.whitened = {v.x() / l00, (v.y() - l10 * v.x() / l00) / l11};
  score.nis = score.whitened.squaredNorm();
  score.log_likelihood = -0.5 * (score.nis + std::log(s.determinant()) + 2.0 * kLogTwoPi);
  score.noise_scale = std::sqrt(noise_var_scale);

  if (!standing) {
    // Huber: an innovation longer than update_clip_sigma (Mahalanobis) moves the state as one of
    // that length would, so one 4-7 sigma fix does not drag it.
    const double length = std::sqrt(score.nis);
    const double weight = length > options_.update_clip_sigma ? options_.update_clip_sigma / length : 1.0;
    state_ += gain * (weight * innovation);
    covariance_ -= gain * covariance_.topRows<2>();
    covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  }
  const double since_update_s = time_s_ - last_update_s_;
  last_update_s_ = time_s_;

  if (++updates_ <= options_.warmup_fixes) return score;
  const double window_c2 = options_.window_clip_sigma * options_.window_clip_sigma;
  const double bounded_nis = std::min(score.whitened.x() * score.whitened.x(), window_c2) +
                             std::min(score.whitened.y() * score.whitened.y(), window_c2);
  nis_ring_[static_cast<std::size_t>(ring_at_)] = bounded_nis;
  ring_at_ = (ring_at_ + 1) % options_.nis_window_fixes;
  ring_count_ = std::min(ring_count_ + 1, options_.nis_window_fixes);
  const double k = options_.cusum_drift_k, clip = options_.cusum_clip_sigma;
  const std::array<double, 4> signed_components{score.whitened.x(), -score.whitened.x(), score.whitened.y(),
                                                -score.whitened.y()};
  if (!standing) {  // a standing car's innovations are checked by the window, not accumulated
    for (std::size_t c = 0; c < cusum_.size(); ++c)
      cusum_[c] = clipped_cusum_step(cusum_[c], signed_components[c], clip, cusum_clip_sd_, k);
  }
  if (ring_count_ < options_.nis_window_fixes) return score;
  score.evaluated = true;
  score.windowed_nis = 0.0;
  for (double value : nis_ring_) score.windowed_nis += value;  // summed afresh: no drift from running sums
  score.cusum = *std::max_element(cusum_.begin(), cusum_.end());
  score.score = std::max({score.windowed_nis / options_.thresholds.windowed_nis,
                          score.cusum / options_.thresholds.cusum,
                          score.nis / (options_.gross_error_sigma * options_.gross_error_sigma)});
  score.alarm = score.score > 1.0;
  // R learnt slowly from the bounded NIS (a stochastic approximation holding its mean at the clipped
  // chi-square's), frozen while a CUSUM is half-way up or the window alarms: a drift builds a
  // CUSUM long before R could grow, and R never leaves [1, cap^2] x the fitted.
  const bool frozen =
      score.cusum > 0.5 * options_.thresholds.cusum || score.windowed_nis > options_.thresholds.windowed_nis;
  if (options_.noise_adaptation_time_s > 0.0 && !standing && !frozen) {
    const double step = std::min(since_update_s, 1.0) / options_.noise_adaptation_time_s;
    const double ratio = bounded_nis / (2.0 * window_clip_mean_);
    log_noise_var_scale_ = std::clamp(log_noise_var_scale_ + step * (ratio - 1.0), 0.0,
                                      2.0 * std::log(options_.noise_scale_cap));
  }
  return score;
}

MonitorScore ConsistencyMonitor::push_fix(double t_s, double lat_deg, double lon_deg) {
  if (!frame_) {
    frame_.emplace(Geodetic{{lat_deg, lon_deg}, 0.0});
    time_s_ = t_s;
    return {};
  }
  const Eigen::Vector3d enu = frame_->enu_from_geodetic(Geodetic{{lat_deg, lon_deg}, 0.0});
  const Eigen::Vector2d en = enu.head<2>();
  if (!initialised_) {
    if (t_s > time_s_)
      uninitialised_distance_m_ += 0.5 * (speed_.at(time_s_) + speed_.at(t_s)) * (t_s - time_s_);
    time_s_ = std::max(time_s_, t_s);
    speed_.drop_before(time_s_);
    rate_.drop_before(time_s_);
    if (try_initialise(t_s, en)) return {};
    // No course yet because the fix has not moved its 2 m: fine while the car stands, an alarm once
    // its wheels say it has driven that far and more (a frozen or stopped fake from the first metre).
    MonitorScore score;
    score.score = uninitialised_distance_m_ / (options_.course_baseline_m + options_.unmoved_fix_slack_m);
    score.evaluated = score.alarm = score.score > 1.0;
    return score;
  }
  if (t_s <= time_s_) return {};  // a repeated epoch carries no new information
  // A held epoch (the same fix again while the wheels turn) is no measurement either, up to the
  // drive's own pattern; a longer hold is checked, so a frozen fake is caught.
  const bool held = lat_deg == last_lat_deg_ && lon_deg == last_lon_deg_ &&
                    speed_.at(t_s) >= options_.noise.standstill_speed_mps;
  last_lat_deg_ = lat_deg, last_lon_deg_ = lon_deg;
  held_in_row_ = held ? held_in_row_ + 1 : 0;
  if (held && held_in_row_ <= options_.held_fixes_skipped) return {};
  propagate_to(t_s);
  return update(en);
}

}  // namespace gnssguard
