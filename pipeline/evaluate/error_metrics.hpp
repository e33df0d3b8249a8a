// Error metrics of a step-distance predictor. RMSE is the real sqrt(mean(e^2)): the paper prints
// (1/N)·sqrt(Σe²), a typo (with it the paper's own RMSE would not exceed its MAE).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gnssguard {

/// Percentiles reported everywhere (and offered as threshold terms).
const std::vector<double>& reported_percentiles();

struct ErrorMetrics {
  double mae_m = 0.0;
  double rmse_m = 0.0;
  double max_m = 0.0;
  double min_m = 0.0;
  std::vector<double> percentiles_m;  ///< of |error|, at reported_percentiles()

  /// Columns in the order of metric_names(): mae rmse max min p50 p90 p95 p99 p99_9.
  std::vector<double> as_row() const;
};

std::vector<std::string> metric_names();

/// Metrics of predicted - target over finite pairs; an empty or all-NaN input is a NumericError.
ErrorMetrics compute_error_metrics(const Eigen::VectorXd& predicted, const Eigen::VectorXd& target);

struct Histogram {
  Eigen::VectorXd bin_edges;
  Eigen::VectorXd counts;
};
/// `bins` equal bins from 0 to the maximum of `values` (non-negative values, e.g. absolute errors).
Histogram make_histogram(const Eigen::VectorXd& values, int bins);

}  // namespace gnssguard
