// Which rows of a CSV stream are new samples. A logger that writes one row per event of any of its
// inputs repeats the last value of the others; these rules pick a stream's own samples back out.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace gnssguard {

enum class SampleRule {
  every_row,      ///< every row is a sample
  rate_hz,        ///< a row at least 1/rate_hz - tolerance_s after the last kept one
  grid_s,         ///< rows within tolerance_s of a grid of step grid_s (its phase found from the rows)
  value_changed,  ///< rows whose values differ from the row before (the first row always)
};

/// The manifest names, in SampleRule order.
const std::vector<std::string>& sample_rule_names();

struct SampleSelection {
  SampleRule rule = SampleRule::every_row;
  double rate_hz = 10.0;      ///< for rate_hz
  double grid_s = 0.1;        ///< for grid_s
  double tolerance_s = 1e-3;  ///< for rate_hz and grid_s
};

/// Indices of the rows `selection` keeps, in order. `t_s` is each row's time, `values` its values
/// (rows = samples; only value_changed reads them).
std::vector<std::size_t> select_samples(const Eigen::VectorXd& t_s, const Eigen::MatrixXd& values,
                                        const SampleSelection& selection);

}  // namespace gnssguard
