// Mean and standard deviations through Eigen's reductions.
#include "stats/moments.hpp"

#include <Eigen/Core>
#include <cmath>

namespace gnssguard {
namespace {

// A copy, not a Map: Eigen's vectorised sum starts at the first aligned element, so summing an
// unaligned buffer in place would add in a different order than an Eigen vector does.
Eigen::VectorXd as_vector(std::span<const double> values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

double sum_of_squared_deviations(std::span<const double> values) {
  const Eigen::VectorXd vector = as_vector(values);
  return (vector.array() - vector.mean()).square().sum();
}

}  // namespace

double mean(std::span<const double> values) {
  if (values.empty()) return NAN;
  return as_vector(values).mean();
}

double sample_standard_deviation(std::span<const double> values) {
  if (values.size() < 2) return 0.0;
  return std::sqrt(sum_of_squared_deviations(values) / static_cast<double>(values.size() - 1));
}

double population_standard_deviation(std::span<const double> values) {
  if (values.empty()) return NAN;
  return std::sqrt(sum_of_squared_deviations(values) / static_cast<double>(values.size()));
}

}  // namespace gnssguard
