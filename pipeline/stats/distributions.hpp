// The null distributions detect designs thresholds from and the bound it reports rates with.
// Boost.Math computes them (Debian's libboost-math-dev, header-only here), so no quantile is hand-rolled.
#pragma once

#include <cstddef>

namespace gnssguard {

/// P(X <= x) for X ~ chi-square with `degrees_of_freedom` (> 0); 0 for x <= 0.
double chi_square_cdf(double x, double degrees_of_freedom);

/// The x with P(X > x) = tail_probability for X ~ chi-square(degrees_of_freedom). tail_probability
/// in (0, 1); tiny tails (1e-12) are computed without cancellation (Boost's complement form).
double chi_square_upper_quantile(double tail_probability, double degrees_of_freedom);

/// The x with P(Z > x) = tail_probability for a standard normal Z.
double normal_upper_quantile(double tail_probability);

/// The exact (Garwood) one-sided upper confidence bound on a Poisson rate per hour, from
/// `event_count` events seen in `hours` of exposure: chi-square(confidence; 2n + 2) / (2 hours).
/// With no events at 95 % this is -ln(0.05) / hours, about 3.0 / hours. Throws NumericError
/// for hours <= 0 or confidence outside (0, 1).
double poisson_rate_upper_bound(std::size_t event_count, double hours, double confidence = 0.95);

}  // namespace gnssguard
