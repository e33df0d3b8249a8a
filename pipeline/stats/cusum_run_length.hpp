// Siegmund's approximation of the one-sided CUSUM's average run length (Siegmund, "Sequential
// Analysis", 1985, eq. 2.57; Basseville and Nikiforov, "Detection of Abrupt Changes", 1993, 5.2):
// the CUSUM thresholds of detect are set from it for a designed false-alarm rate.
#pragma once

namespace gnssguard {

/// Average run length, in samples, of S_i = max(0, S_{i-1} + z_i - k) to the first S_i > h, for
/// independent z_i ~ N(mean, 1): with delta = mean - k and b = h + 1.166,
/// (exp(-2 delta b) + 2 delta b - 1) / (2 delta^2), and b^2 when delta = 0. k >= 0, h >= 0.
double cusum_average_run_length(double drift_k, double threshold_h, double mean = 0.0);

/// The h >= 0 whose in-control (mean 0) average run length is `run_length_samples` (> 1), by
/// bisection on the monotone approximation above. Throws NumericError for k <= 0.
double cusum_threshold_for_run_length(double drift_k, double run_length_samples);

}  // namespace gnssguard
