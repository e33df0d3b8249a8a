#include "detection/evaluation/false_alarm_console.hpp"

#include <fmt/format.h>

#include <cmath>

namespace gnssguard {
namespace {

std::string rate_text(double value) {
  return std::isfinite(value) ? fmt::format("{:.3g}", value) : std::string("-");
}

}  // namespace

std::string clean_false_alarm_lines(const DetectResult& result) {
  std::string text =
      fmt::format("detect: clean test false alarms {:<18} {:>10} {:>9} {:>6} {:>9} {:>9} {:>9}\n", "detector",
                  "threshold", "designed/h", "events", "hours", "rate/h", "upper95/h");
  for (std::size_t d = 0; d < result.detectors.size() && d < result.clean.size(); ++d) {
    const DetectorRecord& detector = result.detectors[d];
    const CleanFalseAlarms& clean = result.clean[d];
    text += fmt::format("detect: clean test false alarms {:<18} {:>10.4g} {:>9} {:>6} {:>9.4g} {:>9} {:>9}\n",
                        detector.id, detector.threshold, rate_text(detector.designed_false_alarms_per_hour),
                        clean.alarm_events, clean.clean_hours, rate_text(clean.false_alarms_per_hour),
                        rate_text(clean.false_alarms_per_hour_upper95));
  }
  return text;
}

std::string equal_false_alarm_lines(const DetectResult& result) {
  if (!result.equal_false_alarm) return {};
  const NamedMatrix& summary = result.equal_false_alarm->summary;
  const auto column = [&](const char* name) { return summary.column_index(name); };
  std::string text = fmt::format(
      "detect: equal false-alarm rate {:<18} {:>8} {:>10} {:>6} {:>9} {:>9} {:>9} (over {:.4g} clean test h; "
      "a detector learning per drive: its own, as above)\n",
      "detector", "target/h", "threshold", "events", "rate/h", "upper95/h", "detected",
      result.equal_false_alarm->clean_hours);
  for (Eigen::Index row = 0; row < summary.values.rows(); ++row) {
    const auto value = [&](const char* name) { return summary.values(row, column(name)); };
    text += fmt::format(
        "detect: equal false-alarm rate {:<18} {:>8.4g} {:>10.4g} {:>6.0f} {:>9} {:>9} {:>9.0f}\n",
        summary.row_names[static_cast<std::size_t>(row)], value("target_per_hour"), value("threshold"),
        value("alarm_events"), rate_text(value("false_alarms_per_hour")),
        rate_text(value("false_alarms_per_hour_upper95")), value("detected_scenarios"));
  }
  return text;
}

}  // namespace gnssguard
