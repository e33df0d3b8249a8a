// Thinning a long series for drawing: a figure 860 pixels wide cannot show 700 000 samples, and
// gnuplot's cairo terminals slow down far faster than linearly on lines that long (the 21-hour
// transfer run spent most of its report in one Figure 5).
#pragma once

#include <Eigen/Core>

namespace gnssguard::report {

/// The most points a figure's series keeps when drawn against the sample index or time: 2 per
/// bucket of 2000 buckets, about two per horizontal pixel of the PNG.
inline constexpr Eigen::Index kMaxDrawnPoints = 4000;

/// Min/max decimation of y(x) for x in increasing order: with more than `max_points` rows, the rows
/// are cut into max_points / 2 runs of consecutive samples and each run keeps its smallest and
/// largest finite y, in their original order, so every peak and trough is still drawn (an all-NaN
/// run keeps one NaN row, so a gap stays a gap). Fewer rows come back unchanged. Returns the kept
/// row indices.
Eigen::VectorX<Eigen::Index> min_max_rows(const Eigen::VectorXd& y,
                                          Eigen::Index max_points = kMaxDrawnPoints);

}  // namespace gnssguard::report
