// Thresholds by design: the threshold that gives a detector's statistic a chosen false-alarm rate
// (alarm events per clean hour) under a model of its null (clean-driving) distribution, instead of
// the maximum or a percentile of a short validation stretch, which promises no rate at all.
// Each detector declares its null model (DetectorSpec::design); design_threshold dispatches on it:
// - empirical_tail: peaks over threshold on the clean validation scores (Davison and Smith, JRSS B
//   1990; Coles, "An Introduction to Statistical Modeling of Extreme Values", 2001, 4-5):
//   exceedances of a base level u are declustered into runs, a generalised Pareto G is fitted to
//   the run maxima's excesses (stats/generalized_pareto; a fitted shape < 0 is replaced by the
//   exponential tail, shape 0, so a bounded fit does not end the design at the sample maximum), and x solves
//   cluster_rate_per_hour(u) (1 - G(x - u)) = R;
// - chi_square: a statistic that is chi-square with k degrees of freedom on clean driving (a
//   normalised innovation squared): x = upper quantile at R / fixes_per_hour;
// - chi: the length of such a vector (a score in sigmas): x = sqrt of that quantile;
// - cusum_arl: a CUSUM of unit-variance normalised increments with drift k: h from Siegmund's
//   average run length (stats/cusum_run_length) = fixes_per_hour / R.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace gnssguard {

/// How a detector's null distribution is modelled when its threshold is designed for a rate.
enum class NullModel {
  empirical_tail,  ///< no closed form: a GPD tail fitted to the clean validation scores
  chi_square,      ///< chi-square with ThresholdDesign::degrees_of_freedom
  chi,        ///< the length of that many independent N(0, 1): |z| for one, a Mahalanobis length for more
  cusum_arl,  ///< CUSUM of N(0, 1) increments with drift ThresholdDesign::cusum_drift
};

/// A detector's declaration of its null model, and (after design) the rate its threshold was set for.
struct ThresholdDesign {
  NullModel null_model = NullModel::empirical_tail;
  double degrees_of_freedom = std::numeric_limits<double>::quiet_NaN();  ///< chi_square and chi only
  double cusum_drift = std::numeric_limits<double>::quiet_NaN();         ///< cusum_arl only: k, in sigmas
  /// The rate the threshold was designed for, per hour; NaN when the threshold comes from a rule.
  double designed_false_alarms_per_hour = std::numeric_limits<double>::quiet_NaN();
};

/// What a design reads: the target rate, the clean validation scores (one vector per contiguous
/// stretch, so runs do not join across stretches), their hours and the fix rate.
struct DesignInputs {
  double false_alarms_per_hour = 1.0;  ///< R > 0
  std::vector<Eigen::VectorXd> validation_scores;
  double validation_hours = 0.0;
  double fixes_per_hour = 36000.0;     ///< 3600 / the nominal epoch (0.1 s on comma2k19)
  double tail_base_percentile = 97.5;  ///< u, for empirical_tail
};

/// The fewest runs above u a tail is fitted to (Coles 2001 advises dozens; ten is the floor where
/// two PWM moments still mean something).
inline constexpr std::size_t kMinTailClusters = 10;

/// The peaks-over-threshold model of one score's tail.
struct TailFit {
  double base_level = 0.0;             ///< u
  std::size_t cluster_count = 0;       ///< runs of consecutive finite scores > u
  double cluster_rate_per_hour = 0.0;  ///< cluster_count / validation_hours
  double fitted_shape = 0.0;           ///< the PWM estimate of xi
  /// The tail used: the PWM fit, or for a fitted shape < 0 the exponential (shape 0, scale = mean
  /// excess): a bounded tail fitted to a few dozen maxima is not extrapolated.
  double shape = 0.0, scale = 0.0;
  /// The x with cluster_rate_per_hour x P(excess > x - u) = rate_per_hour (>= u).
  double threshold_for_rate(double rate_per_hour) const;
};

/// Declusters and fits. DataError naming `detector` with the cluster count when there are fewer
/// than kMinTailClusters runs (or the fit fails): never a silent fallback to a rule.
TailFit fit_score_tail(const DesignInputs& inputs, const std::string& detector);

/// The threshold of `design`'s null model for inputs.false_alarms_per_hour. ConfigError naming
/// `detector` for a model without its parameter (degrees of freedom, drift), a rate that is not
/// > 0, or one at or above the base level's own cluster rate (lower tail_base_percentile).
double design_threshold(const ThresholdDesign& design, const DesignInputs& inputs,
                        const std::string& detector);

}  // namespace gnssguard
