// The one percentile of the tool: detector thresholds, evaluation error percentiles, the synthetic
// calibration table and the report's medians all use it, so "p99" means the same number everywhere.
#pragma once

#include <Eigen/Core>
#include <span>

namespace gnssguard {

/// The p-th percentile (p in [0, 100]) of the finite values of `values` (NaN and infinities are
/// skipped); NaN when none is finite. Linear interpolation between order statistics (numpy's
/// default, Hyndman and Fan 1996 type 7): with the n finite values sorted as x[0] <= ... <= x[n-1]
/// and h = p / 100 * (n - 1), the result is x[floor h] + (h - floor h) * (x[floor h + 1] - x[floor h]).
/// So p = 0 is the minimum, p = 100 the maximum, and p = 50 of an even count is the midpoint of the
/// two middle values (computed as x[k] + 0.5 * (x[k + 1] - x[k])).
double finite_percentile(std::span<const double> values, double p);
double finite_percentile(const Eigen::VectorXd& values, double p);

}  // namespace gnssguard
