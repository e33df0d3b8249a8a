// Percentile by linear interpolation between order statistics.
#include "stats/percentile.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gnssguard {

double finite_percentile(std::span<const double> values, double p) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return NAN;
  std::sort(finite.begin(), finite.end());
  const double position = p / 100.0 * static_cast<double>(finite.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, finite.size() - 1);
  return finite[below] + (position - static_cast<double>(below)) * (finite[above] - finite[below]);
}

double finite_percentile(const Eigen::VectorXd& values, double p) {
  return finite_percentile(std::span<const double>(values.data(), static_cast<std::size_t>(values.size())),
                           p);
}

}  // namespace gnssguard
