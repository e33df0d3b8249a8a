// Designed thresholds of the consistency monitor.
#include "detection/thresholds/monitor_thresholds.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "stats/cusum_run_length.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

/// M(theta), M'(theta), M''(theta) of Y = min(z^2, c^2): Simpson over |z| < c plus the clipped mass.
struct Moments {
  double m0, m1, m2;
};

Moments clipped_mgf(double clip, double theta) {
  constexpr int kIntervals = 400;  // even
  const double h = clip / kIntervals;
  double m0 = 0.0, m1 = 0.0, m2 = 0.0;
  for (int i = 0; i <= kIntervals; ++i) {
    const double z = i * h, z2 = z * z;
    const double weight = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double f = weight * std::exp((theta - 0.5) * z2) * std::sqrt(2.0 / M_PI);  // both signs
    m0 += f, m1 += f * z2, m2 += f * z2 * z2;
  }
  m0 *= h / 3.0, m1 *= h / 3.0, m2 *= h / 3.0;
  const double c2 = clip * clip, mass = std::erfc(clip / std::sqrt(2.0)) * std::exp(theta * c2);
  return {m0 + mass, m1 + mass * c2, m2 + mass * c2 * c2};
}

double standard_normal_upper(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

}  // namespace

double clipped_chi_square_sum_tail(int count, double clip_sigma, double t) {
  if (!std::isfinite(clip_sigma)) return 1.0 - chi_square_cdf(t, count);
  const double n = count, c2 = clip_sigma * clip_sigma;
  if (t >= n * c2) return 0.0;
  // Saddlepoint: K'(theta) = t / n, K' increasing from 0 (theta -> -inf) to c^2 (theta -> +inf).
  const auto cumulant_slope = [&](double theta) {
    const Moments m = clipped_mgf(clip_sigma, theta);
    return m.m1 / m.m0;
  };
  double low = -50.0, high = 50.0;
  for (int i = 0; i < 200 && high - low > 1e-12; ++i) {
    const double middle = 0.5 * (low + high);
    (cumulant_slope(middle) < t / n ? low : high) = middle;
  }
  const double theta = 0.5 * (low + high);
  const Moments m = clipped_mgf(clip_sigma, theta);
  const double k0 = std::log(m.m0), k1 = m.m1 / m.m0, k2 = m.m2 / m.m0 - k1 * k1;
  const double mean = n * clipped_mgf(clip_sigma, 0.0).m1;
  if (std::abs(t - mean) < 1e-6 * mean) return 0.5;  // at the mean the formula is 0 / 0
  const double w = (theta > 0 ? 1.0 : -1.0) * std::sqrt(std::max(0.0, 2.0 * (theta * t - n * k0)));
  const double u = theta * std::sqrt(n * k2);
  const double density = std::exp(-0.5 * w * w) / std::sqrt(2.0 * M_PI);
  return std::clamp(standard_normal_upper(w) + density * (1.0 / u - 1.0 / w), 0.0, 1.0);
}

double clipped_cusum_average_run_length(double drift_k, double clip_sigma, double threshold_h) {
  // Brook and Evans (Biometrika 1972): the CUSUM as a Markov chain on 0 and kCells cells of [0, h];
  // the run length from 0 solves (I - P) L = 1. X = clip(z, c) / sd - k has the normal CDF between
  // its two atoms at -+c / sd - k.
  constexpr int kCells = 100;
  const double sd = clipped_normal_sd(clip_sigma);
  const double low = std::isfinite(clip_sigma) ? -clip_sigma / sd - drift_k : -1e300;
  const double high = std::isfinite(clip_sigma) ? clip_sigma / sd - drift_k : 1e300;
  const auto cdf = [&](double x) {
    if (x < low) return 0.0;
    if (x >= high) return 1.0;
    return 1.0 - standard_normal_upper((x + drift_k) * sd);
  };
  const double w = threshold_h / kCells;
  Eigen::MatrixXd system = Eigen::MatrixXd::Identity(kCells + 1, kCells + 1);
  for (int from = 0; from <= kCells; ++from) {
    const double s = from == 0 ? 0.0 : (from - 0.5) * w;
    system(from, 0) -= cdf(-s);
    for (int to = 1; to <= kCells; ++to) system(from, to) -= cdf(to * w - s) - cdf((to - 1) * w - s);
  }
  const Eigen::VectorXd run_length = system.partialPivLu().solve(Eigen::VectorXd::Ones(kCells + 1));
  return run_length[0];
}

double clipped_cusum_threshold_for_run_length(double drift_k, double clip_sigma, double run_length_samples) {
  if (!(drift_k > 0.0)) throw NumericError("", "", "CUSUM drift k must be > 0 for a finite design");
  if (!(run_length_samples > 1.0)) throw NumericError("", "", "CUSUM run length must be > 1 sample");
  if (clipped_cusum_average_run_length(drift_k, clip_sigma, 0.0) >= run_length_samples) return 0.0;
  double low = 0.0, high = 1.0;
  while (clipped_cusum_average_run_length(drift_k, clip_sigma, high) < run_length_samples) high *= 2.0;
  for (int i = 0; i < 200 && high - low > 1e-7 * high; ++i) {
    const double middle = 0.5 * (low + high);
    (clipped_cusum_average_run_length(drift_k, clip_sigma, middle) < run_length_samples ? low : high) =
        middle;
  }
  return high;
}

double clipped_chi_square_sum_quantile(int count, double clip_sigma, double tail) {
  if (!(tail > 0.0 && tail < 1.0))
    throw NumericError("", "", fmt::format("expected 0 < tail < 1, got {}", tail));
  if (!std::isfinite(clip_sigma)) return chi_square_upper_quantile(tail, count);
  const double c2 = clip_sigma * clip_sigma;
  double low = 0.0, high = count * c2;
  for (int i = 0; i < 200 && high - low > 1e-10 * high; ++i) {
    const double middle = 0.5 * (low + high);
    (clipped_chi_square_sum_tail(count, clip_sigma, middle) > tail ? low : high) = middle;
  }
  return high;
}

MonitorThresholds monitor_thresholds_for_rate(const MonitorOptions& options, double false_alarms_per_hour,
                                              double fix_rate_hz) {
  if (!(false_alarms_per_hour > 0)) {
    throw ConfigError("", "detect.false_alarms_per_hour",
                      fmt::format("expected a rate > 0, got {}", false_alarms_per_hour));
  }
  if (!(fix_rate_hz > 0))
    throw ConfigError("", "fix_rate_hz", fmt::format("expected > 0, got {}", fix_rate_hz));
  const double fixes_per_hour = fix_rate_hz * 3600.0;
  const double nis_tail = 0.5 * false_alarms_per_hour / fixes_per_hour;
  if (!(nis_tail < 1.0)) {
    throw ConfigError("", "detect.false_alarms_per_hour",
                      fmt::format("{} per hour is more than one alarm per fix at {} Hz",
                                  false_alarms_per_hour, fix_rate_hz));
  }
  MonitorThresholds thresholds;
  thresholds.designed_per_hour = false_alarms_per_hour;
  thresholds.designed_fix_rate_hz = fix_rate_hz;
  thresholds.windowed_nis =
      clipped_chi_square_sum_quantile(2 * options.nis_window_fixes, options.window_clip_sigma, nis_tail);
  thresholds.cusum = clipped_cusum_threshold_for_run_length(options.cusum_drift_k, options.cusum_clip_sigma,
                                                            fixes_per_hour / (false_alarms_per_hour / 8.0));
  return thresholds;
}

}  // namespace gnssguard
