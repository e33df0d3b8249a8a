// What the detectors do on the clean test drives: false alarms per hour, the ROC against the
// attacks, and every detector at common false-alarm budgets (the equal-false-alarm comparison).
#pragma once

#include <optional>
#include <vector>

#include "detection/evaluation/clean_drives.hpp"
#include "detection/evaluation/scenario_scoring.hpp"
#include "schema/detect_file.hpp"

namespace gnssguard {

/// /clean/<d> of a detector with this threshold: its alarm events, hours, rate with its bound, and
/// its scores by speed (evaluation/score_by_speed.hpp).
CleanFalseAlarms clean_false_alarms(const CleanTestRun& test, double threshold);

/// The ROC of detector `detector_index` over roc_points thresholds: clean test fixes against the attacks.
RocRecord roc_record(const CleanTestRun& test, const std::vector<ScenarioRun>& runs,
                     std::size_t detector_index, int roc_points);

/// Each detector at each common false-alarm budget: its threshold on the clean test fixes (the
/// ROC's operating point; in-sample by design, so the rates are equal), and every scenario scored
/// again at that threshold. Absent without budgets, scenarios or clean test fixes.
std::optional<EqualFalseAlarmRecord> equal_false_alarm(const std::vector<DetectorSpec>& specs,
                                                       const std::vector<CleanTestRun>& tests,
                                                       const std::vector<ScenarioRun>& runs,
                                                       const CleanDrives& drives,
                                                       const std::vector<double>& targets_per_hour);

}  // namespace gnssguard
