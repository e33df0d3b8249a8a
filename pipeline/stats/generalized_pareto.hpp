// The generalised Pareto distribution (GPD), the limit law of excesses over a high level
// (Pickands 1975; Balkema and de Haan 1974), and its fit by probability-weighted moments (Hosking
// and Wallis, "Parameter and quantile estimation for the generalized Pareto distribution",
// Technometrics 29, 1987). detect's designed thresholds extrapolate a clean score's tail with it.
#pragma once

#include <Eigen/Core>

namespace gnssguard {

/// G(y) = 1 - (1 + shape y / scale)^(-1 / shape) for y >= 0 (1 - exp(-y / scale) at shape 0).
/// shape > 0: heavy tail; shape < 0: bounded by scale / -shape.
struct GeneralizedPareto {
  double shape = 0.0;  ///< xi (Hosking and Wallis's k is -xi)
  double scale = 1.0;  ///< sigma > 0, in the excesses' units

  /// P(Y > excess) for excess >= 0; 0 beyond a bounded tail's end.
  double survival(double excess) const;
  /// The excess y with P(Y > y) = tail_probability, in (0, 1].
  double upper_quantile(double tail_probability) const;
};

/// Probability-weighted-moment fit to excesses (> 0 over the base level; at least 2, not all equal):
/// with a0 the mean and a1 = mean of y_(j) (n - j) / (n - 1) over the ascending order statistics,
/// xi = 2 - a0 / (a0 - 2 a1) and sigma = 2 a0 a1 / (a0 - 2 a1). Hosking and Wallis show it less
/// biased than maximum likelihood below a few hundred excesses, which is what validation offers;
/// it needs shape < 1/2 (a finite variance) to be consistent. Throws NumericError
/// for fewer than 2 excesses, a negative or non-finite one, or no spread.
GeneralizedPareto fit_generalized_pareto_pwm(const Eigen::VectorXd& excesses);

}  // namespace gnssguard
