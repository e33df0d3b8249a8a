// A detector's clean test scores by CAN speed, as multiples of its threshold: whether its noise
// model holds the statistic level from standstill to the freeway (a flat p99 well under 1) or
// whether the false alarms gather at some speeds (issue 12: urban 5-12 m/s).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "detection/evaluation/metrics.hpp"
#include "schema/named_matrix.hpp"

namespace gnssguard {

/// Speed bins' edges, m/s: standstill (below 0.3), crawling, town, road, freeway.
const std::vector<double>& score_by_speed_edges_mps();
/// Columns of score_by_speed: speed_low_mps speed_high_mps fixes median_score_ratio
/// p99_score_ratio max_score_ratio (ratios are score / threshold; NaN for a bin without scores).
const std::vector<std::string>& score_by_speed_columns();

/// One row per speed bin over every finite score of the clean `stretches` with its CAN speed in
/// `speeds_mps` (one vector per stretch, of its length, else DataError). A speed at or above the
/// last edge goes to the last bin. A threshold that is not finite and > 0 gives the raw scores.
NamedMatrix score_by_speed(const std::vector<CleanScores>& stretches,
                           const std::vector<Eigen::VectorXd>& speeds_mps, double threshold);

}  // namespace gnssguard
