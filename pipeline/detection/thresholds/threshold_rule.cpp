// Threshold rules and their calibration on clean scores.
#include "detection/thresholds/threshold_rule.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace gnssguard {
namespace {

double parse_positive(const std::string& text, const std::string& file, const std::string& key,
                      const std::string& what) {
  std::size_t used = 0;
  double value = NAN;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw ConfigError(file, key, fmt::format("expected a number for the {}, got '{}'", what, text));
  }
  return value;
}

}  // namespace

ThresholdRule parse_threshold_rule(const std::string& text, const std::string& key, const std::string& file) {
  ThresholdRule rule;
  rule.text = text;
  std::string head = text;
  if (const auto star = text.find('*'); star != std::string::npos) {
    head = text.substr(0, star);
    rule.margin = parse_positive(text.substr(star + 1), file, key, "margin");
    if (!(rule.margin > 0))
      throw ConfigError(file, key, fmt::format("expected a margin > 0, got {}", rule.margin));
  }
  if (head == "max") return rule;
  const std::string prefix = "percentile:";
  if (head.rfind(prefix, 0) == 0) {
    rule.kind = ThresholdRule::Kind::percentile;
    rule.percentile = parse_positive(head.substr(prefix.size()), file, key, "percentile");
    if (rule.percentile < 0 || rule.percentile > 100) {
      throw ConfigError(file, key, fmt::format("expected a percentile in [0, 100], got {}", rule.percentile));
    }
    return rule;
  }
  throw ConfigError(file, key,
                    fmt::format("unknown threshold rule '{}', expected max or percentile:<p>", text));
}

double calibrate_threshold(const Eigen::VectorXd& clean_scores, const ThresholdRule& rule) {
  const double p = rule.kind == ThresholdRule::Kind::max ? 100.0 : rule.percentile;
  const double value = finite_percentile(clean_scores, p);
  if (std::isnan(value)) {
    throw DataError(
        "", "clean scores",
        fmt::format("expected finite scores to calibrate on, got none of {}", clean_scores.size()));
  }
  return rule.margin * value;
}

}  // namespace gnssguard
