// detect.h5 (detect): every detector's threshold, its scores and alarms on every scenario, the
// attack results, false alarms on the clean test drives, ROC, the equal-false-alarm comparison
// and latency. DetectResult is the file's content as one value: detect computes it, then
// write_detect_file writes it once. Layout in docs/hdf5-schema.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "schema/named_matrix.hpp"

namespace gnssguard::detect_file {
inline constexpr const char* kDetectors = "/detectors";
inline constexpr const char* kScenarios = "/scenarios";
inline constexpr const char* kResultsTable = "/results/table";
inline constexpr const char* kResultsScenario = "/results/scenario";
inline constexpr const char* kResultsDetector = "/results/detector";
inline constexpr const char* kClean = "/clean";
inline constexpr const char* kRoc = "/roc";
inline constexpr const char* kEqualFar = "/equal_far";
inline constexpr const char* kEqualFarTargets = "/equal_far/targets_per_hour";
inline constexpr const char* kEqualFarSummary = "/equal_far/summary";
inline constexpr const char* kEqualFarSummaryDetector = "/equal_far/summary_detector";
inline constexpr const char* kEqualFarTable = "/equal_far/table";
inline constexpr const char* kEqualFarScenario = "/equal_far/scenario";
inline constexpr const char* kEqualFarDetector = "/equal_far/detector";
inline constexpr const char* kLatency = "/latency";
inline constexpr const char* kOnsets = "/onsets";
inline constexpr const char* kOnsetsTable = "/onsets/table";
inline constexpr const char* kOnsetsAttack = "/onsets/attack";
inline constexpr const char* kOnsetsDetector = "/onsets/detector";
inline constexpr const char* kOnsetsCondition = "/onsets/condition";
inline constexpr const char* kOnsetsDriftRate = "/onsets/smallest_drift_rate";
inline constexpr const char* kOnsetsDriftRateDetector = "/onsets/smallest_drift_rate_detector";
inline constexpr const char* kOnsetsDriftRateCar = "/onsets/smallest_drift_rate_car";
}  // namespace gnssguard::detect_file

namespace gnssguard {

/// /detectors/<id>.
struct DetectorRecord {
  std::string id;
  double threshold = 0.0;
  std::string threshold_rule;
  std::string units;
  std::string description;
  std::optional<double> drift_m;  ///< CUSUM only
  /// The rate its threshold was designed for ([detect] false_alarms_per_hour); NaN for a rule.
  double designed_false_alarms_per_hour = std::numeric_limits<double>::quiet_NaN();
};

/// A detector's statistic and alarms on one scenario's fixes.
struct DetectorScores {
  Eigen::VectorXd score;
  std::vector<std::uint8_t> alarm;
};

/// /scenarios/<id>.
struct ScenarioRecord {
  std::string id;  ///< attacks.h5's group name, or trace_<n>
  std::string name;
  std::string source;
  bool external = false;
  /// External traces only (attacks.h5 holds the others): where the track is and the track itself.
  std::int64_t segment = 0;
  std::int64_t onset_fix = 0;
  Eigen::VectorXd spoofed_lat_deg, spoofed_lon_deg;
  std::vector<std::uint8_t> attacked;
  Eigen::VectorXd predicted_step_m;
  Eigen::VectorXd gnss_step_m;
  std::vector<DetectorScores> detectors;  ///< one per DetectResult::detectors
  /// A no-attack control: its spoofed fixes are the true ones, so an alarm on it is a false alarm
  /// and the ROC and detection rates leave it out.
  bool control = false;
  /// A drawn scenario (attacks.h5 `onsets`): its draw index, written as the attribute `draw`; -1 else.
  std::int64_t draw = -1;
};

/// /onsets: the scenarios drawn at many onsets, summarised per base attack, detector and condition.
struct OnsetSummaryRecord {
  double caught_before_offset_m = 3.5;                   ///< [detect] caught_before_offset_m
  std::string interval;                                  ///< how the 95 % intervals are computed
  NamedMatrix table;                                     ///< columns onset_summary_columns()
  std::vector<std::string> attack, detector, condition;  ///< row labels of table
  NamedMatrix smallest_drift_rate;  ///< columns smallest_drift_rate_columns(); may have no rows
  std::vector<std::string> drift_rate_detector, drift_rate_car;  ///< row labels of smallest_drift_rate
};

/// /clean/<id>: false alarms on the held-out clean drives.
struct CleanFalseAlarms {
  double clean_hours = 0.0;
  std::int64_t alarm_events = 0;
  double false_alarms_per_hour = 0.0;
  /// Exact 95 % Poisson upper bound on the rate (stats/distributions poisson_rate_upper_bound); NaN without
  /// hours.
  double false_alarms_per_hour_upper95 = std::numeric_limits<double>::quiet_NaN();
  /// /clean/<id>/by_speed: the scores by CAN speed (detect/score_by_speed.hpp); no rows when absent.
  NamedMatrix by_speed;
};

/// /roc/<id>.
struct RocRecord {
  Eigen::VectorXd threshold, false_alarm_rate, false_alarms_per_hour, detection_probability;
  double auc = 0.0;
};

/// /equal_far.
struct EqualFalseAlarmRecord {
  double clean_hours = 0.0;
  double resolution_per_hour = 0.0;
  std::string threshold_source;
  Eigen::VectorXd targets_per_hour;
  NamedMatrix summary;  ///< row_names: the detector of each row
  NamedMatrix table;    ///< row_names: the detector of each row
  std::vector<std::string> table_scenario;
};

struct DetectResult {
  std::vector<DetectorRecord> detectors;
  double gyro_bias_radps = 0.0;
  double speed_scale = 1.0;
  double prediction_error_term_m = 0.0;
  std::vector<ScenarioRecord> scenarios;
  NamedMatrix results;  ///< per (scenario, detector), columns detect_result_columns(); row labels below
  std::vector<std::string> result_scenario, result_detector;
  std::vector<CleanFalseAlarms> clean;        ///< one per detector
  std::vector<std::optional<RocRecord>> roc;  ///< one per detector; absent without clean test fixes
  std::optional<EqualFalseAlarmRecord> equal_false_alarm;
  std::vector<double> step_us_median;        ///< /latency, one per detector
  std::optional<OnsetSummaryRecord> onsets;  ///< /onsets, only when attacks.h5 has drawn scenarios
};

/// The column names of /results/table and /equal_far/{summary,table}.
const std::vector<std::string>& detect_result_columns();
const std::vector<std::string>& equal_false_alarm_summary_columns();
const std::vector<std::string>& equal_false_alarm_table_columns();
/// The column names of /onsets/table and /onsets/smallest_drift_rate.
const std::vector<std::string>& onset_summary_columns();
const std::vector<std::string>& smallest_drift_rate_columns();

void write_detect_file(const std::filesystem::path& output, const DetectResult& result,
                       const Provenance& provenance);
/// Reads every part back; scenarios come in /scenarios member order. DataError naming the file and
/// dataset for a missing or mis-sized part.
DetectResult read_detect_file(const std::filesystem::path& path);

}  // namespace gnssguard
