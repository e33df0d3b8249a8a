// Thresholds calibrated on clean held-out data: the maximum or a percentile of the clean scores,
// times a margin. The DESIGN's ablation "max versus percentile error" uses exactly these rules.
#pragma once

#include <Eigen/Core>
#include <string>

#include "stats/percentile.hpp"  // finite_percentile, which the rules apply

namespace gnssguard {

struct ThresholdRule {
  enum class Kind { max, percentile };
  Kind kind = Kind::max;
  double percentile = 100.0;  ///< in [0, 100], for Kind::percentile
  double margin = 1.0;        ///< the threshold is margin x the rule's value (> 0)
  std::string text = "max";   ///< as written: detect.h5 records it and detector ids derive from it
};

/// Parses "max" or "percentile:<p>" (p in [0, 100]), optionally followed by "*<margin>", e.g.
/// "percentile:99.5*1.2". Throws ConfigError naming `file` (the manifest) and `key`.
ThresholdRule parse_threshold_rule(const std::string& text, const std::string& key = "threshold",
                                   const std::string& file = "");

/// The rule applied to the finite values of `clean_scores` (NaN are skipped) through
/// stats/percentile.hpp's finite_percentile (max is its p = 100). Throws DataError when no score
/// is finite.
double calibrate_threshold(const Eigen::VectorXd& clean_scores, const ThresholdRule& rule);

}  // namespace gnssguard
