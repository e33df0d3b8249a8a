// False alarms, ROC and the equal-false-alarm comparison on the clean test fixes.
#include "detection/evaluation/false_alarm_comparison.hpp"

#include <limits>

#include "detection/evaluation/score_by_speed.hpp"
#include "detection/thresholds/threshold_rule.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One detector's rows at one budget: every scenario scored at the budget's threshold.
void add_budget_rows(EqualFalseAlarmRecord& equal, Eigen::Index& table_row, const DetectorSpec& spec,
                     std::size_t detector_index, const CleanTestRun& test, double target_per_hour,
                     const std::vector<ScenarioRun>& runs, const CleanDrives& drives) {
  const FalseAlarmOperatingPoint point = threshold_for_false_alarm_rate(test.scores, target_per_hour);
  std::vector<double> times_s;
  std::size_t attacks = 0;
  for (const ScenarioRun& run : runs) {
    const AlignedSegment& segment = drives.segments[run.segment];
    const AttackDetection detection =
        score_attack(segment.t_boot_s, segment.lat_deg, segment.lon_deg, run.track,
                     alarms_above(run.outputs[detector_index].score, point.threshold));
    if (!run.control) ++attacks;  // a control's "detection" is a false alarm, not a detected attack
    if (detection.detected && !run.control) times_s.push_back(detection.time_to_detect_s);
    equal.table.values.row(table_row++) << target_per_hour, point.threshold, (detection.detected ? 1.0 : 0.0),
        detection.time_to_detect_s, detection.offset_at_detection_m, detection.max_undetected_offset_m,
        static_cast<double>(detection.false_alarms_before_onset);
    equal.table_scenario.push_back(run.name);
    equal.table.row_names.push_back(spec.id);
  }
  const double median_s =
      times_s.empty() ? kNaN
                      : finite_percentile(Eigen::Map<const Eigen::VectorXd>(
                                              times_s.data(), static_cast<Eigen::Index>(times_s.size())),
                                          50.0);
  const auto summary_row = static_cast<Eigen::Index>(equal.summary.row_names.size());
  equal.summary.values.row(summary_row) << target_per_hour, point.threshold, point.false_alarms_per_hour,
      static_cast<double>(point.alarm_events),
      attacks > 0 ? static_cast<double>(times_s.size()) / static_cast<double>(attacks) : kNaN, median_s,
      static_cast<double>(times_s.size()), poisson_rate_upper_bound(point.alarm_events, point.clean_hours);
  equal.summary.row_names.push_back(spec.id);
}

}  // namespace

CleanFalseAlarms clean_false_alarms(const CleanTestRun& test, double threshold) {
  const double hours = test.hours();
  std::size_t events = 0;
  for (const auto& alarms : test.alarms) events += alarm_event_count(alarms, 0, alarms.size());
  return {hours, static_cast<std::int64_t>(events), hours > 0.0 ? static_cast<double>(events) / hours : kNaN,
          hours > 0.0 ? poisson_rate_upper_bound(events, hours) : kNaN,
          score_by_speed(test.scores, test.speeds_mps, threshold)};
}

RocRecord roc_record(const CleanTestRun& test, const std::vector<ScenarioRun>& runs,
                     std::size_t detector_index, int roc_points) {
  std::vector<AttackScores> attack_scores;
  for (const ScenarioRun& run : runs) {
    if (!run.control)
      attack_scores.push_back(
          {run.outputs[detector_index].score, run.track.attacked});  // a control is no attack
  }
  const RocCurve roc =
      roc_curve(test.scores, attack_scores,
                roc_thresholds(test.scores, attack_scores, static_cast<std::size_t>(roc_points)));
  const auto points = static_cast<Eigen::Index>(roc.points.size());
  RocRecord record;
  record.threshold.resize(points);
  record.false_alarm_rate.resize(points);
  record.false_alarms_per_hour.resize(points);
  record.detection_probability.resize(points);
  for (Eigen::Index p = 0; p < points; ++p) {
    const RocPoint& point = roc.points[static_cast<std::size_t>(p)];
    record.threshold[p] = point.threshold;
    record.false_alarm_rate[p] = point.false_alarm_rate;
    record.false_alarms_per_hour[p] = point.false_alarms_per_hour;
    record.detection_probability[p] = point.detection_probability;
  }
  record.auc = roc.auc;
  return record;
}

std::optional<EqualFalseAlarmRecord> equal_false_alarm(const std::vector<DetectorSpec>& specs,
                                                       const std::vector<CleanTestRun>& tests,
                                                       const std::vector<ScenarioRun>& runs,
                                                       const CleanDrives& drives,
                                                       const std::vector<double>& targets_per_hour) {
  if (targets_per_hour.empty() || runs.empty() || tests.empty() || tests.front().scores.empty())
    return std::nullopt;
  const auto target_count = targets_per_hour.size();
  EqualFalseAlarmRecord equal;
  equal.summary.values.resize(static_cast<Eigen::Index>(specs.size() * target_count), 8);
  equal.summary.column_names = equal_false_alarm_summary_columns();
  equal.table.values.resize(static_cast<Eigen::Index>(runs.size() * specs.size() * target_count), 7);
  equal.table.column_names = equal_false_alarm_table_columns();
  Eigen::Index table_row = 0;
  for (std::size_t d = 0; d < specs.size(); ++d) {
    for (const double target : targets_per_hour)
      add_budget_rows(equal, table_row, specs[d], d, tests[d], target, runs, drives);
  }
  equal.clean_hours = tests.front().hours();
  equal.resolution_per_hour = 1.0 / equal.clean_hours;
  equal.threshold_source = "clean test fixes (in-sample: each detector's ROC at the target rate)";
  equal.targets_per_hour =
      Eigen::Map<const Eigen::VectorXd>(targets_per_hour.data(), static_cast<Eigen::Index>(target_count));
  return equal;
}

}  // namespace gnssguard
