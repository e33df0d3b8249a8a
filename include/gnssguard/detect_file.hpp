// gnssguard's public API: the detect.h5 a run wrote (docs/hdf5-schema.md), read into values:
// every detector with its threshold, its score and alarms on every scenario, the false alarms on
// the clean test drives and the results table.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gnssguard::api {

struct DetectorInfo {
  std::string id;
  double threshold = 0.0;
  std::string threshold_rule;
  std::string units;
  std::string description;
};

/// One detector on one scenario: its statistic (NaN where not evaluated) and alarms per fix.
struct ScenarioScores {
  std::vector<double> score;
  std::vector<std::uint8_t> alarm;
};

struct ScenarioInfo {
  std::string id;
  std::string name;
  std::string source;
  bool control = false;                   ///< a no-attack control: an alarm on it is a false alarm
  std::vector<std::uint8_t> attacked;     ///< per fix
  std::vector<ScenarioScores> detectors;  ///< one per DetectFile::detectors, same order
};

/// One detector's false alarms on the held-out clean drives.
struct CleanFalseAlarms {
  double clean_hours = 0.0;
  std::int64_t alarm_events = 0;
  double false_alarms_per_hour = 0.0;
  double false_alarms_per_hour_upper95 = 0.0;  ///< exact 95 % Poisson upper bound; NaN without hours
};

/// /results/table: one row per (scenario, detector), one column per name in `columns`.
struct ResultsTable {
  std::vector<std::string> columns;
  std::vector<std::string> scenario, detector;  ///< each row's labels
  std::vector<std::vector<double>> rows;
};

struct DetectFile {
  std::vector<DetectorInfo> detectors;
  std::vector<ScenarioInfo> scenarios;
  std::vector<CleanFalseAlarms> clean;  ///< one per detector
  ResultsTable results;
};

/// Reads a detect.h5. Throws naming the file and dataset for a missing or mis-sized part.
DetectFile read_detect_file(const std::filesystem::path& detect_h5);

}  // namespace gnssguard::api
