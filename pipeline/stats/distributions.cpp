#include "stats/distributions.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>

#include "core/error.hpp"

namespace gnssguard {

namespace {
// Errors as exceptions (Boost's default policy), never a silent NaN for an argument out of range.
void check_probability(double probability, const char* what) {
  if (!(probability > 0.0 && probability < 1.0)) {
    throw NumericError("", "", std::string(what) + " must be in (0, 1)");
  }
}
}  // namespace

double chi_square_cdf(double x, double degrees_of_freedom) {
  if (!(degrees_of_freedom > 0.0)) throw NumericError("", "", "chi-square degrees of freedom must be > 0");
  if (!(x > 0.0)) return 0.0;
  return boost::math::cdf(boost::math::chi_squared_distribution<double>(degrees_of_freedom), x);
}

double chi_square_upper_quantile(double tail_probability, double degrees_of_freedom) {
  check_probability(tail_probability, "chi-square tail probability");
  if (!(degrees_of_freedom > 0.0)) throw NumericError("", "", "chi-square degrees of freedom must be > 0");
  const boost::math::chi_squared_distribution<double> distribution(degrees_of_freedom);
  return boost::math::quantile(boost::math::complement(distribution, tail_probability));
}

double normal_upper_quantile(double tail_probability) {
  check_probability(tail_probability, "normal tail probability");
  return boost::math::quantile(
      boost::math::complement(boost::math::normal_distribution<double>(), tail_probability));
}

double poisson_rate_upper_bound(std::size_t event_count, double hours, double confidence) {
  if (!(hours > 0.0)) throw NumericError("", "", "Poisson rate bound needs hours > 0");
  check_probability(confidence, "Poisson bound confidence");
  const boost::math::chi_squared_distribution<double> distribution(2.0 * static_cast<double>(event_count) +
                                                                   2.0);
  return boost::math::quantile(distribution, confidence) / (2.0 * hours);
}

}  // namespace gnssguard
