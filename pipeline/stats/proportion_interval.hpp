// The one interval on a proportion of the tool: detection probabilities over many onsets.
#pragma once

#include <cstddef>

namespace gnssguard {

struct ProportionInterval {
  double estimate = 0.0;  ///< successes / trials; NaN without trials
  double lower = 0.0;
  double upper = 1.0;
};

/// The exact (Clopper-Pearson) two-sided interval on a binomial proportion: the beta quantiles
/// Beta((1 - c) / 2; k, n - k + 1) and Beta((1 + c) / 2; k + 1, n - k), with lower 0 for k = 0 and
/// upper 1 for k = n. Exact, so never narrower than it should be: 0 of 50 gives [0, 0.0711].
/// Without trials the estimate is NaN and the interval [0, 1]. Throws NumericError for
/// successes > trials or confidence outside (0, 1).
ProportionInterval proportion_interval(std::size_t successes, std::size_t trials, double confidence = 0.95);

}  // namespace gnssguard
