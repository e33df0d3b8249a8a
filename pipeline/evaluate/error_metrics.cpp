// Error metrics, percentiles and histograms.
#include "evaluate/error_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "stats/percentile.hpp"

namespace gnssguard {

const std::vector<double>& reported_percentiles() {
  static const std::vector<double> percentiles = {50.0, 90.0, 95.0, 99.0, 99.9};
  return percentiles;
}

std::vector<std::string> metric_names() {
  return {"mae_m", "rmse_m", "max_m", "min_m", "p50_m", "p90_m", "p95_m", "p99_m", "p99_9_m"};
}

std::vector<double> ErrorMetrics::as_row() const {
  std::vector<double> row = {mae_m, rmse_m, max_m, min_m};
  row.insert(row.end(), percentiles_m.begin(), percentiles_m.end());
  return row;
}

ErrorMetrics compute_error_metrics(const Eigen::VectorXd& predicted, const Eigen::VectorXd& target) {
  if (predicted.size() != target.size()) {
    throw std::logic_error("compute_error_metrics: predictions and targets differ in length");  // a bug
  }
  std::vector<double> absolute;
  double sum_abs = 0.0, sum_square = 0.0;
  for (Eigen::Index i = 0; i < predicted.size(); ++i) {
    const double error = predicted[i] - target[i];
    if (!std::isfinite(error)) continue;
    absolute.push_back(std::abs(error));
    sum_abs += std::abs(error);
    sum_square += error * error;
  }
  if (absolute.empty()) throw NumericError("", "", "no finite prediction error to measure");
  ErrorMetrics metrics;
  const auto count = static_cast<double>(absolute.size());
  metrics.mae_m = sum_abs / count;
  metrics.rmse_m = std::sqrt(sum_square / count);
  metrics.max_m = *std::max_element(absolute.begin(), absolute.end());
  metrics.min_m = *std::min_element(absolute.begin(), absolute.end());
  for (double p : reported_percentiles()) metrics.percentiles_m.push_back(finite_percentile(absolute, p));
  return metrics;
}

Histogram make_histogram(const Eigen::VectorXd& values, int bins) {
  Histogram histogram;
  const double top = values.size() > 0 ? values.maxCoeff() : 1.0;
  const double width = top > 0.0 ? top / bins : 1.0 / bins;
  histogram.bin_edges = Eigen::VectorXd::LinSpaced(bins + 1, 0.0, width * bins);
  histogram.counts = Eigen::VectorXd::Zero(bins);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    const auto bin = std::min<Eigen::Index>(bins - 1, static_cast<Eigen::Index>(values[i] / width));
    histogram.counts[bin] += 1.0;
  }
  return histogram;
}

}  // namespace gnssguard
