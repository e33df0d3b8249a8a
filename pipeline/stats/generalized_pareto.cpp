#include "stats/generalized_pareto.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace gnssguard {
namespace {
// Below this |shape| the exponential limit is used: the power form loses digits to cancellation.
constexpr double kExponentialShape = 1e-9;
}  // namespace

double GeneralizedPareto::survival(double excess) const {
  if (!(excess > 0.0)) return 1.0;
  if (std::abs(shape) < kExponentialShape) return std::exp(-excess / scale);
  const double base = 1.0 + shape * excess / scale;
  if (base <= 0.0) return 0.0;  // past the end of a bounded (shape < 0) tail
  return std::pow(base, -1.0 / shape);
}

double GeneralizedPareto::upper_quantile(double tail_probability) const {
  if (!(tail_probability > 0.0 && tail_probability <= 1.0)) {
    throw NumericError("", "", "GPD tail probability must be in (0, 1]");
  }
  if (std::abs(shape) < kExponentialShape) return -scale * std::log(tail_probability);
  return scale / shape * (std::pow(tail_probability, -shape) - 1.0);
}

GeneralizedPareto fit_generalized_pareto_pwm(const Eigen::VectorXd& excesses) {
  const auto n = static_cast<std::size_t>(excesses.size());
  if (n < 2) throw NumericError("", "", "a GPD fit needs at least 2 excesses");
  std::vector<double> sorted(excesses.data(), excesses.data() + n);
  for (double y : sorted) {
    if (!std::isfinite(y) || y < 0.0) throw NumericError("", "", "GPD excesses must be finite and >= 0");
  }
  std::sort(sorted.begin(), sorted.end());
  if (sorted.front() == sorted.back()) throw NumericError("", "", "GPD excesses have no spread");
  double a0 = 0.0, a1 = 0.0;
  for (std::size_t j = 0; j < n;
       ++j) {  // j from 0: weight (n - 1 - j) / (n - 1) is (n - j') / (n - 1) for j' = j + 1
    a0 += sorted[j];
    a1 += sorted[j] * static_cast<double>(n - 1 - j) / static_cast<double>(n - 1);
  }
  a0 /= static_cast<double>(n);
  a1 /= static_cast<double>(n);
  const double denominator = a0 - 2.0 * a1;
  if (!(denominator > 0.0)) {
    throw NumericError("", "", "GPD PWM fit: a0 <= 2 a1, the sample has no tail of this family (shape >= 1)");
  }
  return {2.0 - a0 / denominator, 2.0 * a0 * a1 / denominator};
}

}  // namespace gnssguard
