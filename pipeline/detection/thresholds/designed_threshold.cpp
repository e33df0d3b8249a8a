// Peaks over threshold on clean validation scores, and the closed-form designs.
#include "detection/thresholds/designed_threshold.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/concatenate.hpp"
#include "core/error.hpp"
#include "stats/cusum_run_length.hpp"
#include "stats/distributions.hpp"
#include "stats/generalized_pareto.hpp"
#include "stats/percentile.hpp"

namespace gnssguard {
namespace {

/// The maximum of each run of consecutive scores > level (NaN ends a run: it never alarms), the
/// way alarm events are counted.
std::vector<double> run_maxima_above(const std::vector<Eigen::VectorXd>& stretches, double level) {
  std::vector<double> maxima;
  for (const Eigen::VectorXd& score : stretches) {
    bool in_run = false;
    for (Eigen::Index i = 0; i < score.size(); ++i) {
      if (!(score[i] > level)) {
        in_run = false;
        continue;
      }
      if (!in_run) maxima.push_back(score[i]);
      maxima.back() = std::max(maxima.back(), score[i]);
      in_run = true;
    }
  }
  return maxima;
}

void require_rate(double rate_per_hour, const std::string& detector) {
  if (!(rate_per_hour > 0.0) || !std::isfinite(rate_per_hour)) {
    throw ConfigError(
        "", "detect.false_alarms_per_hour",
        fmt::format("detector '{}': expected a designed rate > 0 per hour, got {}", detector, rate_per_hour));
  }
}

}  // namespace

double TailFit::threshold_for_rate(double rate_per_hour) const {
  const double tail_probability = rate_per_hour / cluster_rate_per_hour;
  if (!(tail_probability < 1.0)) return base_level;
  return base_level + GeneralizedPareto{shape, scale}.upper_quantile(tail_probability);
}

TailFit fit_score_tail(const DesignInputs& inputs, const std::string& detector) {
  const std::string key = fmt::format("detector '{}' clean validation scores", detector);
  if (!(inputs.validation_hours > 0.0))
    throw DataError("", key, "no clean validation driving to fit a tail on (0 h)");
  TailFit fit;
  fit.base_level = finite_percentile(concatenate(inputs.validation_scores), inputs.tail_base_percentile);
  if (std::isnan(fit.base_level)) throw DataError("", key, "no finite score to fit a tail on");
  const std::vector<double> maxima = run_maxima_above(inputs.validation_scores, fit.base_level);
  fit.cluster_count = maxima.size();
  if (fit.cluster_count < kMinTailClusters) {
    throw DataError(
        "", key,
        fmt::format("{} runs above the base level p{} = {:.4g} in {:.3g} h, a tail fit needs at least {}: "
                    "give more validation driving or lower detect.tail_base_percentile",
                    fit.cluster_count, inputs.tail_base_percentile, fit.base_level, inputs.validation_hours,
                    kMinTailClusters));
  }
  fit.cluster_rate_per_hour = static_cast<double>(fit.cluster_count) / inputs.validation_hours;
  Eigen::VectorXd excesses(static_cast<Eigen::Index>(maxima.size()));
  for (std::size_t c = 0; c < maxima.size(); ++c)
    excesses[static_cast<Eigen::Index>(c)] = maxima[c] - fit.base_level;
  try {
    const GeneralizedPareto gpd = fit_generalized_pareto_pwm(excesses);
    fit.fitted_shape = gpd.shape;
    fit.shape = gpd.shape;
    fit.scale = gpd.scale;
    if (gpd.shape < 0.0) {
      // A bounded tail from a few dozen maxima ends near (PWM: even below) the largest one, and a
      // designed rate far beyond the data then lands on the validation maximum: the max rule's
      // failure again. Use the exponential tail instead (shape 0, scale = mean excess, its ML fit).
      fit.shape = 0.0;
      fit.scale = excesses.mean();
    }
  } catch (const NumericError& error) {
    throw DataError("", key,
                    fmt::format("GPD fit to {} run maxima failed: {}", fit.cluster_count, error.what()));
  }
  return fit;
}

double design_threshold(const ThresholdDesign& design, const DesignInputs& inputs,
                        const std::string& detector) {
  require_rate(inputs.false_alarms_per_hour, detector);
  switch (design.null_model) {
    case NullModel::empirical_tail: {
      const TailFit fit = fit_score_tail(inputs, detector);
      if (!(inputs.false_alarms_per_hour < fit.cluster_rate_per_hour)) {
        throw ConfigError("", "detect.false_alarms_per_hour",
                          fmt::format("detector '{}': the designed {} per hour is not below the {:.4g} per "
                                      "hour of runs above the base "
                                      "level p{}: lower detect.tail_base_percentile",
                                      detector, inputs.false_alarms_per_hour, fit.cluster_rate_per_hour,
                                      inputs.tail_base_percentile));
      }
      return fit.threshold_for_rate(inputs.false_alarms_per_hour);
    }
    case NullModel::chi_square:
    case NullModel::chi: {
      if (!(design.degrees_of_freedom > 0.0))
        throw ConfigError(
            "", "detect",
            fmt::format("detector '{}': a chi-square design needs degrees of freedom > 0", detector));
      // Every alarm event starts with an exceedance: a per-fix tail of R / fixes_per_hour bounds the event
      // rate by R.
      const double square = chi_square_upper_quantile(inputs.false_alarms_per_hour / inputs.fixes_per_hour,
                                                      design.degrees_of_freedom);
      return design.null_model == NullModel::chi ? std::sqrt(square) : square;
    }
    case NullModel::cusum_arl: {
      if (!(design.cusum_drift > 0.0))
        throw ConfigError("", "detect",
                          fmt::format("detector '{}': a CUSUM design needs a drift k > 0", detector));
      return cusum_threshold_for_run_length(design.cusum_drift,
                                            inputs.fixes_per_hour / inputs.false_alarms_per_hour);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace gnssguard
