#include "stats/proportion_interval.hpp"

#include <boost/math/distributions/beta.hpp>
#include <limits>

#include "core/error.hpp"

namespace gnssguard {

ProportionInterval proportion_interval(std::size_t successes, std::size_t trials, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw NumericError("", "", "proportion interval confidence must be in (0, 1)");
  if (successes > trials) throw NumericError("", "", "proportion interval: more successes than trials");
  ProportionInterval interval;
  if (trials == 0) {
    interval.estimate = std::numeric_limits<double>::quiet_NaN();
    return interval;
  }
  const auto k = static_cast<double>(successes);
  const auto n = static_cast<double>(trials);
  const double tail = 0.5 * (1.0 - confidence);
  interval.estimate = k / n;
  interval.lower = successes == 0
                       ? 0.0
                       : boost::math::quantile(boost::math::beta_distribution<double>(k, n - k + 1.0), tail);
  interval.upper = successes == trials ? 1.0
                                       : boost::math::quantile(boost::math::complement(
                                             boost::math::beta_distribution<double>(k + 1.0, n - k), tail));
  return interval;
}

}  // namespace gnssguard
