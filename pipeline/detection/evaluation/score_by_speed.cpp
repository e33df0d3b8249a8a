// Clean test scores binned by CAN speed.
#include "detection/evaluation/score_by_speed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "stats/percentile.hpp"

namespace gnssguard {

const std::vector<double>& score_by_speed_edges_mps() {
  static const std::vector<double> edges = {0.0, 0.3, 2.0, 5.0, 8.0, 12.0, 16.0, 20.0, 25.0, 30.0, 40.0};
  return edges;
}

const std::vector<std::string>& score_by_speed_columns() {
  static const std::vector<std::string> names = {"speed_low_mps",      "speed_high_mps",  "fixes",
                                                 "median_score_ratio", "p99_score_ratio", "max_score_ratio"};
  return names;
}

NamedMatrix score_by_speed(const std::vector<CleanScores>& stretches,
                           const std::vector<Eigen::VectorXd>& speeds_mps, double threshold) {
  if (stretches.size() != speeds_mps.size()) {
    throw DataError(
        "", "clean test scores",
        fmt::format("{} score stretches but {} speed stretches", stretches.size(), speeds_mps.size()));
  }
  const std::vector<double>& edges = score_by_speed_edges_mps();
  const std::size_t bins = edges.size() - 1;
  const double scale = std::isfinite(threshold) && threshold > 0.0 ? threshold : 1.0;
  std::vector<std::vector<double>> ratios(bins);
  for (std::size_t s = 0; s < stretches.size(); ++s) {
    const Eigen::VectorXd& scores = stretches[s].score;
    if (scores.size() != speeds_mps[s].size()) {
      throw DataError(
          "", "clean test scores",
          fmt::format("stretch {}: {} scores but {} speeds", s, scores.size(), speeds_mps[s].size()));
    }
    for (Eigen::Index i = 0; i < scores.size(); ++i) {
      const double speed = speeds_mps[s][i];
      if (!std::isfinite(scores[i]) || !std::isfinite(speed)) continue;
      const auto upper = std::upper_bound(edges.begin(), edges.end(), std::max(speed, 0.0));
      const auto bin = std::min<std::size_t>(static_cast<std::size_t>(upper - edges.begin()) - 1, bins - 1);
      ratios[bin].push_back(scores[i] / scale);
    }
  }
  NamedMatrix table;
  table.column_names = score_by_speed_columns();
  table.values.resize(static_cast<Eigen::Index>(bins), static_cast<Eigen::Index>(table.column_names.size()));
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t b = 0; b < bins; ++b) {
    const std::vector<double>& r = ratios[b];
    const double max = r.empty() ? kNaN : *std::max_element(r.begin(), r.end());
    table.values.row(static_cast<Eigen::Index>(b)) << edges[b], edges[b + 1], static_cast<double>(r.size()),
        r.empty() ? kNaN : finite_percentile(r, 50.0), r.empty() ? kNaN : finite_percentile(r, 99.0), max;
  }
  return table;
}

}  // namespace gnssguard
