// The public detect.h5 values from the schema's reader (schema/detect_file), the one reader of it.
#include "gnssguard/detect_file.hpp"

#include "schema/detect_file.hpp"

namespace gnssguard::api {

DetectFile read_detect_file(const std::filesystem::path& detect_h5) {
  const DetectResult result = gnssguard::read_detect_file(detect_h5);
  DetectFile file;
  for (const auto& detector : result.detectors) {
    file.detectors.push_back(
        {detector.id, detector.threshold, detector.threshold_rule, detector.units, detector.description});
  }
  for (const auto& scenario : result.scenarios) {
    ScenarioInfo info;
    info.id = scenario.id;
    info.name = scenario.name;
    info.source = scenario.source;
    info.control = scenario.control;
    info.attacked = scenario.attacked;
    for (const auto& scores : scenario.detectors) {
      info.detectors.push_back(
          {{scores.score.data(), scores.score.data() + scores.score.size()}, scores.alarm});
    }
    file.scenarios.push_back(std::move(info));
  }
  for (const auto& clean : result.clean) {
    file.clean.push_back({clean.clean_hours, clean.alarm_events, clean.false_alarms_per_hour,
                          clean.false_alarms_per_hour_upper95});
  }
  file.results.columns = result.results.column_names;
  file.results.scenario = result.result_scenario;
  file.results.detector = result.result_detector;
  for (Eigen::Index row = 0; row < result.results.values.rows(); ++row) {
    std::vector<double> values(static_cast<std::size_t>(result.results.values.cols()));
    for (Eigen::Index column = 0; column < result.results.values.cols(); ++column) {
      values[static_cast<std::size_t>(column)] = result.results.values(row, column);
    }
    file.results.rows.push_back(std::move(values));
  }
  return file;
}

}  // namespace gnssguard::api
