#include "stats/cusum_run_length.hpp"

#include <cmath>

#include "core/error.hpp"

namespace gnssguard {

namespace {
// Siegmund's correction for the overshoot of a Gaussian random walk over the boundary.
constexpr double kOvershootCorrection = 1.166;
}  // namespace

double cusum_average_run_length(double drift_k, double threshold_h, double mean) {
  if (!(drift_k >= 0.0) || !(threshold_h >= 0.0)) throw NumericError("", "", "CUSUM k and h must be >= 0");
  const double delta = mean - drift_k;
  const double b = threshold_h + kOvershootCorrection;
  if (std::abs(delta) < 1e-9) return b * b;
  return (std::exp(-2.0 * delta * b) + 2.0 * delta * b - 1.0) / (2.0 * delta * delta);
}

double cusum_threshold_for_run_length(double drift_k, double run_length_samples) {
  if (!(drift_k > 0.0)) throw NumericError("", "", "CUSUM drift k must be > 0 for a finite design");
  if (!(run_length_samples > 1.0)) throw NumericError("", "", "CUSUM run length must be > 1 sample");
  if (cusum_average_run_length(drift_k, 0.0) >= run_length_samples) return 0.0;
  double low = 0.0;
  double high = 1.0;
  while (cusum_average_run_length(drift_k, high) < run_length_samples) high *= 2.0;
  for (int iteration = 0; iteration < 200 && high - low > 1e-12 * high; ++iteration) {
    const double middle = 0.5 * (low + high);
    (cusum_average_run_length(drift_k, middle) < run_length_samples ? low : high) = middle;
  }
  return high;
}

}  // namespace gnssguard
