// The steering-versus-yaw-rate fit and its residual.
#include "signal/steering_residual.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "signal/interpolate.hpp"

namespace gnssguard {
namespace {

// Centred moving average over [t - window / 2, t + window / 2) with a two-pointer sweep; NaN where
// the window reaches past either end of the segment.
Eigen::VectorXd moving_average(const Eigen::VectorXd& t_s, const Eigen::VectorXd& value, double window_s) {
  const Eigen::Index n = t_s.size();
  Eigen::VectorXd out = Eigen::VectorXd::Constant(n, NAN);
  if (n == 0) return out;
  const double half_s = 0.5 * window_s;
  Eigen::Index begin = 0, end = 0;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    while (end < n && t_s[end] < t_s[i] + half_s) sum += value[end++];
    while (begin < end && t_s[begin] < t_s[i] - half_s) sum -= value[begin++];
    if (t_s[i] - half_s >= t_s[0] && t_s[i] + half_s <= t_s[n - 1] && end > begin)
      out[i] = sum / static_cast<double>(end - begin);
  }
  return out;
}

}  // namespace

SteeringYawSamples steering_yaw_samples(const Eigen::VectorXd& t_yaw_s, const Eigen::VectorXd& yaw_rate_radps,
                                        const Eigen::VectorXd& t_speed_s, const Eigen::VectorXd& speed_mps,
                                        const Eigen::VectorXd& t_steering_s,
                                        const Eigen::VectorXd& steering_deg) {
  if (t_yaw_s.size() != yaw_rate_radps.size())
    throw DataError("", "yaw rate",
                    fmt::format("{} times for {} values", t_yaw_s.size(), yaw_rate_radps.size()));
  const Eigen::VectorXd speed = interpolate_linear_sorted(t_speed_s, speed_mps, t_yaw_s);
  const Eigen::VectorXd steering = interpolate_linear_sorted(t_steering_s, steering_deg, t_yaw_s);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < t_yaw_s.size(); ++i) {
    if (std::isfinite(speed[i]) && std::isfinite(steering[i]) && std::isfinite(yaw_rate_radps[i]))
      kept.push_back(i);
  }
  const auto n = static_cast<Eigen::Index>(kept.size());
  SteeringYawSamples out{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index i = kept[static_cast<std::size_t>(k)];
    out.t_s[k] = t_yaw_s[i];
    out.yaw_rate_radps[k] = yaw_rate_radps[i];
    out.speed_mps[k] = speed[i];
    out.steering_deg[k] = steering[i];
  }
  return out;
}

SteeringResidual fit_steering_residual(const std::vector<SteeringYawSamples>& segments,
                                       const SteeringResidualOptions& options) {
  // Sums for the least-squares line y = a x + b over the moving samples.
  double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (const SteeringYawSamples& s : segments) {
    for (Eigen::Index i = 0; i < s.t_s.size(); ++i) {
      if (!(s.speed_mps[i] > options.min_speed_mps)) continue;
      const double x = s.speed_mps[i] * s.steering_deg[i], y = s.yaw_rate_radps[i];
      n += 1.0, sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y;
    }
  }
  const double var_x = sxx - sx * sx / n, var_y = syy - sy * sy / n, cov = sxy - sx * sy / n;
  if (n < 10.0 || !(var_x > 0.0)) {
    throw DataError(
        "", "steering residual",
        fmt::format("expected at least 10 samples above {} m/s with varying speed x steering, got {}",
                    options.min_speed_mps, n));
  }
  SteeringResidual fit;
  fit.samples = static_cast<std::size_t>(n);
  fit.slope_radps_per_mps_deg = cov / var_x;
  fit.offset_radps = (sy - fit.slope_radps_per_mps_deg * sx) / n;
  fit.correlation = var_y > 0.0 ? cov / std::sqrt(var_x * var_y) : 0.0;
  double raw = 0.0, smoothed = 0.0;
  for (const SteeringYawSamples& s : segments) {
    const Eigen::VectorXd x = s.speed_mps.cwiseProduct(s.steering_deg);
    const Eigen::VectorXd x_smooth = moving_average(s.t_s, x, options.smoothing_window_s);
    const Eigen::VectorXd y_smooth = moving_average(s.t_s, s.yaw_rate_radps, options.smoothing_window_s);
    for (Eigen::Index i = 0; i < s.t_s.size(); ++i) {
      if (!(s.speed_mps[i] > options.min_speed_mps)) continue;
      const double e = s.yaw_rate_radps[i] - fit.slope_radps_per_mps_deg * x[i] - fit.offset_radps;
      raw += e * e;
      if (!std::isfinite(x_smooth[i]) || !std::isfinite(y_smooth[i])) continue;
      const double e_smooth = y_smooth[i] - fit.slope_radps_per_mps_deg * x_smooth[i] - fit.offset_radps;
      smoothed += e_smooth * e_smooth;
      ++fit.smoothed_samples;
    }
  }
  fit.residual_rms_radps = std::sqrt(raw / n);
  fit.smoothed_residual_rms_radps =
      fit.smoothed_samples > 0 ? std::sqrt(smoothed / static_cast<double>(fit.smoothed_samples)) : NAN;
  return fit;
}

}  // namespace gnssguard
