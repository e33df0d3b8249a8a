// The heading-rate fusion: propagation, the sources' gated and Huber-weighted updates, their noise
// learning and time-outs.
#include "detection/heading/heading_fusion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "core/error.hpp"

namespace gnssguard {
namespace {

using S = HeadingState;

void require(bool ok, const std::string& field, const std::string& range, double value) {
  if (!ok) throw std::invalid_argument(fmt::format("{}: expected {}, got {}", field, range, value));
}

double square(double v) { return v * v; }

}  // namespace

void HeadingFusionOptions::validate() const {
  require(yaw_acceleration_radps2_per_sqrt_hz > 0, "yaw_acceleration_radps2_per_sqrt_hz", "> 0",
          yaw_acceleration_radps2_per_sqrt_hz);
  require(initial_yaw_rate_sigma_radps > 0, "initial_yaw_rate_sigma_radps", "> 0",
          initial_yaw_rate_sigma_radps);
  require(standstill_speed_mps >= 0, "standstill_speed_mps", ">= 0", standstill_speed_mps);
  require(standstill_rate_sigma_radps > 0, "standstill_rate_sigma_radps", "> 0", standstill_rate_sigma_radps);
  require(huber_sigmas > 0, "huber_sigmas", "> 0", huber_sigmas);
  require(gate_sigmas >= huber_sigmas, "gate_sigmas", ">= huber_sigmas", gate_sigmas);
  require(noise_learning_time_s > 0, "noise_learning_time_s", "> 0", noise_learning_time_s);
  require(time_out_s > 0, "time_out_s", "> 0", time_out_s);
  require(hold_out_s >= 0, "hold_out_s", ">= 0", hold_out_s);
  require(rate_error_correlation_s > 0, "rate_error_correlation_s", "> 0", rate_error_correlation_s);
  require(gyro.wobble_correlation_s > 0, "gyro.wobble_correlation_s", "> 0", gyro.wobble_correlation_s);
  require(gyro.wobble_radps >= 0, "gyro.wobble_radps", ">= 0", gyro.wobble_radps);
  require(steering.steering_ratio > 0, "steering.steering_ratio", "> 0", steering.steering_ratio);
  require(steering.wheelbase_m > 0, "steering.wheelbase_m", "> 0", steering.wheelbase_m);
  require(wheel_speed.track_width_m > 0, "wheel_speed.track_width_m", "> 0", wheel_speed.track_width_m);
  for (const auto& [name, low, value, high] :
       {std::tuple{"gyro.noise_sigma_radps", gyro.min_noise_sigma_radps, gyro.noise_sigma_radps,
                   gyro.max_noise_sigma_radps},
        std::tuple{"steering.noise_sigma_radps", steering.min_noise_sigma_radps, steering.noise_sigma_radps,
                   steering.max_noise_sigma_radps},
        std::tuple{"wheel_speed.noise_sigma_radps", wheel_speed.min_noise_sigma_radps,
                   wheel_speed.noise_sigma_radps, wheel_speed.max_noise_sigma_radps}}) {
    require(low > 0 && low <= value && value <= high, name, fmt::format("within [{}, {}], > 0", low, high),
            value);
  }
}

S::Vector propagate_heading_state(const S::Vector& x, double dt_s, const HeadingFusionOptions& options) {
  S::Vector next = x;
  next[S::gyro_wobble] *= std::exp(-dt_s / options.gyro.wobble_correlation_s);
  return next;
}

S::Matrix heading_transition_jacobian(double dt_s, const HeadingFusionOptions& options) {
  S::Matrix f = S::Matrix::Identity();
  f(S::gyro_wobble, S::gyro_wobble) = std::exp(-dt_s / options.gyro.wobble_correlation_s);
  return f;
}

S::Matrix heading_process_noise(double dt_s, const HeadingFusionOptions& options) {
  S::Matrix q = S::Matrix::Zero();
  const double decay = std::exp(-dt_s / options.gyro.wobble_correlation_s);
  const double walk = options.steering.constant_walk_per_sqrt_s;
  q(S::yaw_rate, S::yaw_rate) = square(options.yaw_acceleration_radps2_per_sqrt_hz) * dt_s;
  q(S::gyro_bias, S::gyro_bias) = square(options.gyro.bias_walk_radps_per_sqrt_s) * dt_s;
  q(S::gyro_scale, S::gyro_scale) = square(options.gyro.scale_walk_per_sqrt_s) * dt_s;
  q(S::gyro_wobble, S::gyro_wobble) = square(options.gyro.wobble_radps) * (1.0 - decay * decay);
  q(S::steering_offset, S::steering_offset) = square(walk) * dt_s;
  q(S::steering_gain, S::steering_gain) = square(walk) * dt_s;
  q(S::understeer_gradient, S::understeer_gradient) = square(1e-3 * walk) * dt_s;
  q(S::wheel_radius_difference, S::wheel_radius_difference) =
      square(options.wheel_speed.radius_difference_walk_per_sqrt_s) * dt_s;
  return q;
}

S::Vector heading_prior_state(const HeadingFusionOptions& options) {
  S::Vector x = S::Vector::Zero();
  x[S::understeer_gradient] = options.steering.understeer_prior_rad_per_mps2;
  return x;
}

S::Matrix heading_prior_covariance(const HeadingFusionOptions& options) {
  S::Vector sigma;
  sigma[S::yaw_rate] = options.initial_yaw_rate_sigma_radps;
  sigma[S::gyro_bias] = options.gyro.bias_prior_sigma_radps;
  sigma[S::gyro_scale] = options.gyro.scale_prior_sigma;
  sigma[S::gyro_wobble] = options.gyro.wobble_radps;
  sigma[S::steering_offset] = options.steering.offset_prior_sigma_deg;
  sigma[S::steering_gain] = options.steering.gain_prior_sigma;
  sigma[S::understeer_gradient] = options.steering.understeer_prior_sigma_rad_per_mps2;
  sigma[S::wheel_radius_difference] = options.wheel_speed.radius_difference_prior_sigma;
  return sigma.array().square().matrix().asDiagonal();
}

HeadingFusion::HeadingFusion(HeadingFusionOptions options)
    : options_(std::move(options)),
      x_(heading_prior_state(options_)),
      p_(heading_prior_covariance(options_)) {
  options_.validate();
  const auto source = [](double sigma, double low, double high) {
    Source s;
    s.noise_variance = square(sigma), s.min_variance = square(low), s.max_variance = square(high);
    return s;
  };
  const auto& g = options_.gyro;
  const auto& st = options_.steering;
  const auto& w = options_.wheel_speed;
  gyro_ = source(g.noise_sigma_radps, g.min_noise_sigma_radps, g.max_noise_sigma_radps);
  steering_ = source(st.noise_sigma_radps, st.min_noise_sigma_radps, st.max_noise_sigma_radps);
  wheel_speed_ = source(w.noise_sigma_radps, w.min_noise_sigma_radps, w.max_noise_sigma_radps);
}

SourcePrediction HeadingFusion::predict(const Observation& o, const S::Vector& x) const {
  const double speed = std::isfinite(sample_.speed_mps) ? sample_.speed_mps : 0.0;
  if (o.kind == 0) return predict_gyro_radps(x);
  if (o.kind == 1) return predict_steering_residual_radps(x, sample_.steering_deg, speed, options_.steering);
  return predict_wheel_speed_rate_radps(x, speed, options_.wheel_speed);
}

namespace {

// A plain (Gaussian) scalar update of x, p.
void update(S::Vector& x, S::Matrix& p, const SourcePrediction& prediction, double observation,
            double variance_r) {
  const S::Vector ph = p * prediction.jacobian;
  const double s = prediction.jacobian.dot(ph) + variance_r;
  const S::Vector gain = ph / s;
  x -= gain * (prediction.value - observation);
  p -= gain * ph.transpose();
}

}  // namespace

HeadingFusion::CrossCheck HeadingFusion::cross_check(const Observation& o,
                                                     const std::vector<Observation>& all,
                                                     const Observation* excluded) const {
  S::Vector x = x_;
  S::Matrix p = p_;
  for (const Observation& other : all) {
    if (&other == &o || &other == excluded || other.source->status.timed_out) continue;
    update(x, p, predict(other, x), other.value, other.source->noise_variance + other.extra_variance);
  }
  const SourcePrediction prediction = predict(o, x);
  CrossCheck check;
  check.innovation = prediction.value - o.value;
  check.variance =
      prediction.jacobian.dot(p * prediction.jacobian) + o.source->noise_variance + o.extra_variance;
  check.test_ratio = square(check.innovation) / (square(options_.gate_sigmas) * check.variance);
  return check;
}

void HeadingFusion::judge(Observation& o, const CrossCheck& check) {
  const double innovation = check.innovation, variance = check.variance;
  Source& source = *o.source;
  HeadingSourceStatus& status = source.status;
  status.present = true;
  status.innovation_radps = innovation;
  status.innovation_variance_radps2 = variance;
  status.test_ratio = check.test_ratio;
  status.innovation_rejected = status.test_ratio > 1.0;
  status.fused = false;
  const double t = std::abs(innovation) / std::sqrt(variance);
  o.huber_weight = t > options_.huber_sigmas ? options_.huber_sigmas / t : 1.0;
  status.weight = o.huber_weight;
  // The time-out: a source that has not passed for time_out_s is held out for hold_out_s, then
  // given another chance; one still wrong fails again and is held out again.
  if (status.timed_out && time_s_ >= source.held_until_s) {
    // Back from a hold-out, as EKF2 resets a source it had rejected: the source's own offset is set
    // so that it agrees with the others now (a gyro whose bias jumped keeps its new bias), with its
    // prior variance; a source that is still broken fails again at the next turn.
    status.timed_out = false;
    source.last_pass_s = time_s_;
    reset_offset(o, innovation);
    o.reset = true;  // its innovation was against the old offset: fused from the next sample on
    return;
  }
  if (!status.innovation_rejected && !status.timed_out) source.last_pass_s = time_s_;
  if (!status.timed_out && time_s_ - source.last_pass_s > options_.time_out_s) {
    status.timed_out = true;
    source.held_until_s = time_s_ + options_.hold_out_s;
    ++status.time_out_count;
  }
  if (status.innovation_rejected || status.timed_out) {
    ++status.rejected_count;
    return;
  }
  // The noise moves slowly towards what the cross-checked innovation says (clipped at 3 sigmas: an
  // outlier cannot raise it), within the source's bounds. Against the other sources, the
  // innovation's variance is the source's noise plus what the others leave uncertain.
  const double clipped = std::min(square(innovation), 9.0 * variance);
  const double rate = std::min(1.0, last_dt_s_ / options_.noise_learning_time_s);
  const double target = clipped - (variance - source.noise_variance);
  source.noise_variance = std::clamp(source.noise_variance + rate * (target - source.noise_variance),
                                     source.min_variance, source.max_variance);
  status.noise_sigma_radps = std::sqrt(source.noise_variance);
}

void HeadingFusion::reset_offset(const Observation& o, double innovation) {
  const int k = o.kind == 0 ? S::gyro_bias : o.kind == 1 ? S::steering_offset : S::wheel_radius_difference;
  const SourcePrediction prediction = predict(o, x_);
  if (std::abs(prediction.jacobian[k]) < 1e-9) return;
  const double prior = heading_prior_covariance(options_)(k, k);
  x_[k] -= innovation / prediction.jacobian[k];
  p_.row(k).setZero();
  p_.col(k).setZero();
  p_(k, k) = prior;
  clamp_state();
}

void HeadingFusion::fuse(const Observation& o) {
  HeadingSourceStatus& status = o.source->status;
  if (status.innovation_rejected || status.timed_out || o.reset) return;
  // Huber: beyond huber_sigmas of the cross-check, the sample counts as if its variance grew with it.
  update(x_, p_, predict(o, x_), o.value, (o.source->noise_variance + o.extra_variance) / o.huber_weight);
  p_ = 0.5 * (p_ + p_.transpose());
  clamp_state();
  status.fused = true;
  ++status.fused_count;
}

void HeadingFusion::fuse_zero_rate() {
  const double variance = p_(S::yaw_rate, S::yaw_rate) + square(options_.standstill_rate_sigma_radps);
  const S::Vector gain = p_.col(S::yaw_rate) / variance;
  x_ -= gain * x_[S::yaw_rate];
  p_ -= gain * p_.row(S::yaw_rate);
  p_ = 0.5 * (p_ + p_.transpose());
}

void HeadingFusion::clamp_state() {
  const auto clamp = [this](int i, double low, double high) { x_[i] = std::clamp(x_[i], low, high); };
  const auto& st = options_.steering;
  clamp(S::steering_offset, -st.max_offset_deg, st.max_offset_deg);
  clamp(S::steering_gain, -st.max_gain_error, st.max_gain_error);
  clamp(S::understeer_gradient, st.min_understeer_rad_per_mps2, st.max_understeer_rad_per_mps2);
  const double radius = options_.wheel_speed.max_radius_difference;
  clamp(S::wheel_radius_difference, -radius, radius);
  clamp(S::gyro_scale, -0.5, 0.5);
  // A wobble beyond 3 sigmas is no wobble: without the bound, a gyro's turn that a stuck source
  // contradicts could be explained away as wobble, and the honest source would be the one rejected.
  const double wobble = 3.0 * options_.gyro.wobble_radps;
  clamp(S::gyro_wobble, -wobble, wobble);
}

HeadingEstimate HeadingFusion::push(const HeadingSample& sample) {
  const double dt_s = std::isfinite(sample.dt_s) && sample.dt_s > 0 ? sample.dt_s : 0.0;
  time_s_ += dt_s;
  last_dt_s_ = dt_s;
  if (dt_s > 0) {
    const S::Matrix f = heading_transition_jacobian(dt_s, options_);
    x_ = propagate_heading_state(x_, dt_s, options_);
    p_ = f * p_ * f.transpose() + heading_process_noise(dt_s, options_);
  }
  sample_ = sample;
  for (Source* s : {&gyro_, &steering_, &wheel_speed_}) s->status.present = false;
  const bool standing =
      std::isfinite(sample.speed_mps) && std::abs(sample.speed_mps) < options_.standstill_speed_mps;
  const bool moving = std::isfinite(sample.speed_mps) && !standing;
  const double speed = moving ? sample.speed_mps : 0.0;
  if (standing) fuse_zero_rate();
  // Standing, the steering and the wheels say nothing the zero-rate update has not said.
  std::vector<Observation> observations;
  observations.reserve(3);
  if (std::isfinite(sample.gyro_radps)) observations.push_back({&gyro_, 0, sample.gyro_radps, 0.0});
  if (moving && std::isfinite(sample.steering_deg)) {
    const double model = steering_model_rate_radps(x_, sample.steering_deg, speed, options_.steering);
    observations.push_back({&steering_, 1, 0.0, square(options_.steering.relative_noise * model)});
  }
  if (moving && std::isfinite(sample.rear_left_mps) && std::isfinite(sample.rear_right_mps)) {
    observations.push_back(
        {&wheel_speed_, 2,
         wheel_speed_rate_radps(sample.rear_left_mps, sample.rear_right_mps, options_.wheel_speed), 0.0});
  }
  std::vector<CrossCheck> checks;
  checks.reserve(observations.size());
  for (const Observation& o : observations) checks.push_back(cross_check(o, observations, nullptr));
  // One broken source fails every cross-check it takes part in: with three or more, the worst
  // failing source is left out of the others' checks (fault exclusion, as RAIM does).
  const auto failing =
      std::count_if(checks.begin(), checks.end(), [](const CrossCheck& c) { return c.test_ratio > 1.0; });
  if (failing >= 2 && observations.size() >= 3) {
    const auto worst =
        static_cast<std::size_t>(std::max_element(checks.begin(), checks.end(),
                                                  [](const CrossCheck& a, const CrossCheck& b) {
                                                    return a.test_ratio < b.test_ratio;
                                                  }) -
                                 checks.begin());
    for (std::size_t j = 0; j < observations.size(); ++j) {
      if (j != worst) checks[j] = cross_check(observations[j], observations, &observations[worst]);
    }
  }
  for (std::size_t j = 0; j < observations.size(); ++j) judge(observations[j], checks[j]);
  for (const Observation& o : observations) fuse(o);
  return {x_[S::yaw_rate], std::sqrt(std::max(0.0, p_(S::yaw_rate, S::yaw_rate))), gyro_.status,
          steering_.status, wheel_speed_.status};
}

HeadingSample heading_sample(const DetectorInput& input, Eigen::Index fix, double speed_scale) {
  HeadingSample sample;
  sample.dt_s = fix > 0 ? input.dt_s[fix - 1] : 0.0;
  sample.speed_mps = speed_scale * input.can_speed_mps[fix];
  if (input.has_gyro()) sample.gyro_radps = input.gyro_down_radps[fix];
  if (input.steering_deg.size() == input.fix_count()) sample.steering_deg = input.steering_deg[fix];
  if (input.has_rear_wheel_speeds()) {
    sample.rear_left_mps = input.wheel_speed_rear_left_mps[fix];
    sample.rear_right_mps = input.wheel_speed_rear_right_mps[fix];
  }
  return sample;
}

FusedHeadingRate fuse_heading_rate(const DetectorInput& input, const HeadingFusionOptions& options,
                                   double speed_scale) {
  const Eigen::Index n = input.fix_count();
  if (input.can_speed_mps.size() != n)
    throw DataError("", "can_speed_mps",
                    fmt::format("expected {} values, got {}", n, input.can_speed_mps.size()));
  FusedHeadingRate out{Eigen::VectorXd(n), Eigen::VectorXd(n), {}, {}, {}};
  for (auto* v : {&out.gyro, &out.steering, &out.wheel_speed}) v->reserve(static_cast<std::size_t>(n));
  HeadingFusion fusion(options);
  for (Eigen::Index i = 0; i < n; ++i) {
    const HeadingEstimate e = fusion.push(heading_sample(input, i, speed_scale));
    out.rate_radps[i] = e.rate_radps;
    out.sigma_radps[i] = e.sigma_radps;
    out.gyro.push_back(e.gyro);
    out.steering.push_back(e.steering);
    out.wheel_speed.push_back(e.wheel_speed);
  }
  out.final_state = fusion.state();
  return out;
}

}  // namespace gnssguard
