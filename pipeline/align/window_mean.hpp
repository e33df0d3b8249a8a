// A stream's mean over a window centred on each query: the integral of its linear interpolation over
// [t - half_width, t + half_width], clipped to the stream's span, divided by the clipped width. At a
// rate well above the queries' it is the mean of the samples in the window (decimation without
// aliasing); for a slower stream, or a zero half width, it tends to the interpolated value.
#pragma once

#include <Eigen/Core>

namespace gnssguard {

/// Column `column` of `values` (one row per sample of `t`, strictly increasing) averaged over
/// [q - half_width_s, q + half_width_s] at each query q, sorted in non-decreasing order. NaN for a
/// query outside [t.front(), t.back()] or NaN, and for a stream of fewer than two samples. A length
/// mismatch, a column out of range or decreasing queries are bugs (std::logic_error): ingest checks
/// the streams and align sorts the fixes.
Eigen::VectorXd window_means_sorted(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                    Eigen::Index column, const Eigen::VectorXd& t_queries,
                                    double half_width_s);

}  // namespace gnssguard
