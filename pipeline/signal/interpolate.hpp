// Linear interpolation of a sampled sensor stream at query times (the paper interpolates CAN and
// IMU to each GNSS fix). Never extrapolates: queries outside [t.front(), t.back()] give NaN.
#pragma once

#include <Eigen/Core>

namespace gnssguard {

/// Index i of the first sample with t[i] <= t[i-1] (or NaN at i), or -1 when t is strictly
/// increasing. Interpolation requires -1; ingest checks it and reports the index.
Eigen::Index first_non_increasing_index(const Eigen::VectorXd& t);

/// v linearly interpolated at t_query: exactly v[i] when t_query == t[i], NaN outside
/// [t.front(), t.back()], for an empty stream or a NaN query. O(log n).
/// Precondition: t strictly increasing. Throws DataError when t and v differ in length.
double interpolate_linear(const Eigen::VectorXd& t, const Eigen::VectorXd& v, double t_query);

/// Interpolation at many queries sorted in non-decreasing order, in O(n + m) with a moving cursor.
/// NaN queries give NaN and are skipped by the order check. Throws DataError when t and v differ
/// in length or the queries decrease.
Eigen::VectorXd interpolate_linear_sorted(const Eigen::VectorXd& t, const Eigen::VectorXd& v,
                                          const Eigen::VectorXd& t_queries);

/// The same for column `col` of `values` (one row per sample of t).
Eigen::VectorXd interpolate_column_sorted(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                          Eigen::Index col, const Eigen::VectorXd& t_queries);

/// Every column of `values` at the sorted queries: a t_queries.size() x values.cols() matrix.
Eigen::MatrixXd interpolate_columns_sorted(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                           const Eigen::VectorXd& t_queries);

}  // namespace gnssguard
