// Mean and standard deviation. Both standard deviations are kept, by name: the evaluation's spread
// over training seeds is the sample one (n - 1: a handful of seeds estimates the seed-to-seed
// spread), the synthetic calibration's sensor noise the population one (n: thousands of samples
// describe the stream itself).
#pragma once

#include <span>

namespace gnssguard {

/// Arithmetic mean; NaN for no values. Summed as Eigen sums (pairwise over SIMD lanes), so it is the
/// same number Eigen's VectorXd::mean() gives.
double mean(std::span<const double> values);

/// sqrt(sum (x - mean)^2 / (n - 1)); 0 for fewer than 2 values (no spread to estimate).
double sample_standard_deviation(std::span<const double> values);

/// sqrt(sum (x - mean)^2 / n); NaN for no values.
double population_standard_deviation(std::span<const double> values);

}  // namespace gnssguard
