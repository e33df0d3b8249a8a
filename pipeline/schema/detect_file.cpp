// detect.h5: writing a DetectResult in the order the file has always had (the dataset bytes and
// layout depend on it), and reading it back.
#include "schema/detect_file.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace detect_file;  // this file is the schema: its paths read unqualified

namespace {

constexpr std::size_t kScenariosPerCacheRelease = 100;  // scenarios written between metadata releases

void write_detectors(Hdf5Writer& writer, const DetectResult& result) {
  std::vector<std::string> ids;
  for (const DetectorRecord& detector : result.detectors) ids.push_back(detector.id);
  writer.create_group(kDetectors);
  writer.set_attribute(kDetectors, "names", ids);
  writer.set_attribute(kDetectors, "gyro_bias_radps", result.gyro_bias_radps);
  writer.set_attribute(kDetectors, "speed_scale", result.speed_scale);
  writer.set_attribute(kDetectors, "prediction_error_term_m", result.prediction_error_term_m);
  for (const DetectorRecord& detector : result.detectors) {
    const std::string group = std::string(kDetectors) + "/" + detector.id;
    writer.create_group(group);
    writer.set_attribute(group, "threshold", detector.threshold);
    writer.set_attribute(group, "threshold_rule", detector.threshold_rule);
    writer.set_attribute(group, "units", detector.units);
    writer.set_attribute(group, "description", detector.description);
    if (detector.drift_m) writer.set_attribute(group, "drift_m", *detector.drift_m);
    writer.set_attribute(group, "designed_false_alarms_per_hour", detector.designed_false_alarms_per_hour);
  }
}

void write_scenario(Hdf5Writer& writer, const ScenarioRecord& scenario,
                    const std::vector<DetectorRecord>& detectors) {
  const std::string group = std::string(kScenarios) + "/" + scenario.id;
  writer.write(group + "/predicted_step_m", scenario.predicted_step_m,
               {"m", {}, "LSTM step prediction from fix i to i+1"});
  writer.write(group + "/gnss_step_m", scenario.gnss_step_m,
               {"m", {}, "step distance of the (spoofed) fixes"});
  writer.set_attribute(group, "name", scenario.name);
  writer.set_attribute(group, "source", scenario.source);
  writer.set_attribute(group, "external", static_cast<std::int64_t>(scenario.external ? 1 : 0));
  writer.set_attribute(group, "control", static_cast<std::int64_t>(scenario.control ? 1 : 0));
  if (scenario.draw >= 0) writer.set_attribute(group, "draw", scenario.draw);
  if (scenario.external) {  // attacks.h5 does not hold these tracks, so detect.h5 keeps them
    writer.set_attribute(group, "segment", scenario.segment);
    writer.set_attribute(group, "onset_fix", scenario.onset_fix);
    writer.write(group + "/spoofed_lat_deg", scenario.spoofed_lat_deg,
                 {"deg", {}, "the external trace on the segment's fixes"});
    writer.write(group + "/spoofed_lon_deg", scenario.spoofed_lon_deg, {"deg", {}, ""});
    writer.write(group + "/attacked", scenario.attacked, {"1", {}, "1 on the trace's fixes"});
  }
  for (std::size_t d = 0; d < detectors.size(); ++d) {
    writer.write(group + "/" + detectors[d].id + "/score", scenario.detectors[d].score,
                 {detectors[d].units, {}, "detector statistic"});
    writer.write(group + "/" + detectors[d].id + "/alarm", scenario.detectors[d].alarm,
                 {"1", {}, "score > threshold"});
  }
}

void write_clean_and_roc(Hdf5Writer& writer, const DetectResult& result) {
  for (std::size_t d = 0; d < result.detectors.size(); ++d) {
    const std::string& id = result.detectors[d].id;
    const std::string group = std::string(kClean) + "/" + id;
    writer.create_group(group);
    writer.set_attribute(group, "clean_hours", result.clean[d].clean_hours);
    writer.set_attribute(group, "alarm_events", result.clean[d].alarm_events);
    writer.set_attribute(group, "false_alarms_per_hour", result.clean[d].false_alarms_per_hour);
    writer.set_attribute(group, "false_alarms_per_hour_upper95",
                         result.clean[d].false_alarms_per_hour_upper95);
    const NamedMatrix& by_speed = result.clean[d].by_speed;
    if (by_speed.values.rows() > 0) {
      writer.write(group + "/by_speed", by_speed.values,
                   {"m/s,m/s,1,1,1,1", by_speed.column_names,
                    "clean test scores by CAN speed, as multiples of the threshold"});
    }
    if (!result.roc[d]) continue;
    const RocRecord& roc = *result.roc[d];
    const std::string roc_group = std::string(kRoc) + "/" + id;
    writer.write(roc_group + "/threshold", roc.threshold, {result.detectors[d].units, {}, ""});
    writer.write(roc_group + "/false_alarm_rate", roc.false_alarm_rate,
                 {"1", {}, "fraction of clean test fixes above the threshold"});
    writer.write(roc_group + "/false_alarms_per_hour", roc.false_alarms_per_hour,
                 {"1/h", {}, "alarm events per hour of clean driving"});
    writer.write(roc_group + "/detection_probability", roc.detection_probability,
                 {"1", {}, "fraction of scenarios detected"});
    writer.set_attribute(roc_group, "auc", roc.auc);
  }
}

void write_equal_false_alarm(Hdf5Writer& writer, const EqualFalseAlarmRecord& equal) {
  writer.create_group(kEqualFar);
  writer.set_attribute(kEqualFar, "clean_hours", equal.clean_hours);
  writer.set_attribute(kEqualFar, "resolution_per_hour", equal.resolution_per_hour);
  writer.set_attribute(kEqualFar, "threshold_source", equal.threshold_source);
  writer.write(kEqualFarTargets, equal.targets_per_hour, {"1/h", {}, "common false-alarm budgets"});
  writer.write(kEqualFarSummary, equal.summary.values,
               {"1/h,threshold units,1/h,1,1,s,1,1/h", equal_false_alarm_summary_columns(),
                "per (detector, target): the operating point and how many scenarios it detects"});
  writer.write(kEqualFarSummaryDetector, equal.summary.row_names, {"1", {}, "row labels of summary"});
  writer.write(kEqualFarTable, equal.table.values,
               {"1/h,threshold units,1,s,m,m,1", equal_false_alarm_table_columns(),
                "per (detector, target, scenario)"});
  writer.write(kEqualFarScenario, equal.table_scenario, {"1", {}, "row labels of table"});
  writer.write(kEqualFarDetector, equal.table.row_names, {"1", {}, "row labels of table"});
}

void write_onsets(Hdf5Writer& writer, const OnsetSummaryRecord& onsets) {
  writer.create_group(kOnsets);
  writer.set_attribute(kOnsets, "caught_before_offset_m", onsets.caught_before_offset_m);
  writer.set_attribute(kOnsets, "interval", onsets.interval);
  writer.write(kOnsetsTable, onsets.table.values,
               {"1,1,1,1,1,1,1,1,1,1,m,m,s,s,m/s", onset_summary_columns(),
                "per (attack, detector, condition) over the drawn onsets"});
  writer.write(kOnsetsAttack, onsets.attack, {"1", {}, "row labels of table: the base attack"});
  writer.write(kOnsetsDetector, onsets.detector, {"1", {}, "row labels of table"});
  writer.write(kOnsetsCondition, onsets.condition, {"1", {}, "row labels of table: all or a class"});
  if (onsets.smallest_drift_rate.values.rows() == 0) return;  // no cross-track drift was drawn
  writer.write(kOnsetsDriftRate, onsets.smallest_drift_rate.values,
               {"m/s,1,1,1,m/s,1", smallest_drift_rate_columns(),
                "per (detector, test car): the smallest cross-track drift rate caught before the offset"});
  writer.write(kOnsetsDriftRateDetector, onsets.drift_rate_detector, {"1", {}, "row labels"});
  writer.write(kOnsetsDriftRateCar, onsets.drift_rate_car, {"1", {}, "row labels"});
}

OnsetSummaryRecord read_onsets(const Hdf5Reader& reader) {
  OnsetSummaryRecord onsets;
  onsets.caught_before_offset_m = reader.number_attribute(kOnsets, "caught_before_offset_m");
  onsets.interval = reader.string_attribute(kOnsets, "interval");
  onsets.table = read_named_matrix(reader, kOnsetsTable);
  onsets.attack = reader.read_strings(kOnsetsAttack);
  onsets.detector = reader.read_strings(kOnsetsDetector);
  onsets.condition = reader.read_strings(kOnsetsCondition);
  const auto rows = static_cast<std::size_t>(onsets.table.values.rows());
  if (onsets.attack.size() != rows || onsets.detector.size() != rows || onsets.condition.size() != rows)
    throw DataError(reader.path().string(), kOnsets, fmt::format("{} rows but other label counts", rows));
  if (!reader.has(kOnsetsDriftRate)) return onsets;
  onsets.smallest_drift_rate = read_named_matrix(reader, kOnsetsDriftRate);
  onsets.drift_rate_detector = reader.read_strings(kOnsetsDriftRateDetector);
  onsets.drift_rate_car = reader.read_strings(kOnsetsDriftRateCar);
  const auto drift_rows = static_cast<std::size_t>(onsets.smallest_drift_rate.values.rows());
  if (onsets.drift_rate_detector.size() != drift_rows || onsets.drift_rate_car.size() != drift_rows)
    throw DataError(reader.path().string(), kOnsetsDriftRate,
                    fmt::format("{} rows but other label counts", drift_rows));
  return onsets;
}

std::optional<double> optional_number(const Hdf5Reader& reader, const std::string& object,
                                      const std::string& name) {
  try {
    return reader.number_attribute(object, name);
  } catch (const DataError&) {
    return std::nullopt;  // an attribute only some groups have (CUSUM's drift_m) or older files lack
  }
}

DetectorRecord read_detector(const Hdf5Reader& reader, const std::string& id) {
  const std::string group = std::string(kDetectors) + "/" + id;
  return {id,
          reader.number_attribute(group, "threshold"),
          reader.string_attribute(group, "threshold_rule"),
          reader.string_attribute(group, "units"),
          reader.string_attribute(group, "description"),
          optional_number(reader, group, "drift_m"),
          optional_number(reader, group, "designed_false_alarms_per_hour")
              .value_or(std::numeric_limits<double>::quiet_NaN())};
}

ScenarioRecord read_scenario(const Hdf5Reader& reader, const std::string& id,
                             const std::vector<DetectorRecord>& detectors) {
  const std::string group = std::string(kScenarios) + "/" + id;
  ScenarioRecord scenario;
  scenario.id = id;
  scenario.name = reader.string_attribute(group, "name");
  scenario.source = reader.string_attribute(group, "source");
  scenario.external = reader.integer_attribute(group, "external") != 0;
  scenario.control = optional_number(reader, group, "control").value_or(0.0) != 0.0;
  scenario.draw = static_cast<std::int64_t>(optional_number(reader, group, "draw").value_or(-1.0));
  scenario.predicted_step_m = reader.read_vector(group + "/predicted_step_m");
  const Eigen::Index fixes = scenario.predicted_step_m.size();
  scenario.gnss_step_m = reader.read_vector(group + "/gnss_step_m", fixes);
  if (scenario.external) {
    scenario.segment = reader.integer_attribute(group, "segment");
    scenario.onset_fix = reader.integer_attribute(group, "onset_fix");
    scenario.spoofed_lat_deg = reader.read_vector(group + "/spoofed_lat_deg", fixes);
    scenario.spoofed_lon_deg = reader.read_vector(group + "/spoofed_lon_deg", fixes);
    scenario.attacked = reader.read_uint8(group + "/attacked", fixes);
  }
  for (const DetectorRecord& detector : detectors) {
    DetectorScores scores;
    scores.score = reader.read_vector(group + "/" + detector.id + "/score", fixes);
    scores.alarm = reader.read_uint8(group + "/" + detector.id + "/alarm", fixes);
    scenario.detectors.push_back(std::move(scores));
  }
  return scenario;
}

RocRecord read_roc(const Hdf5Reader& reader, const std::string& group) {
  RocRecord roc;
  roc.threshold = reader.read_vector(group + "/threshold");
  roc.false_alarm_rate = reader.read_vector(group + "/false_alarm_rate", roc.threshold.size());
  roc.false_alarms_per_hour = reader.read_vector(group + "/false_alarms_per_hour", roc.threshold.size());
  roc.detection_probability = reader.read_vector(group + "/detection_probability", roc.threshold.size());
  roc.auc = reader.number_attribute(group, "auc");
  return roc;
}

EqualFalseAlarmRecord read_equal_false_alarm(const Hdf5Reader& reader) {
  EqualFalseAlarmRecord equal;
  equal.clean_hours = reader.number_attribute(kEqualFar, "clean_hours");
  equal.resolution_per_hour = reader.number_attribute(kEqualFar, "resolution_per_hour");
  equal.threshold_source = reader.string_attribute(kEqualFar, "threshold_source");
  equal.targets_per_hour = reader.read_vector(kEqualFarTargets);
  equal.summary = read_named_matrix(reader, kEqualFarSummary, kEqualFarSummaryDetector);
  equal.table = read_named_matrix(reader, kEqualFarTable, kEqualFarDetector);
  equal.table_scenario = reader.read_strings(kEqualFarScenario);
  if (static_cast<Eigen::Index>(equal.table_scenario.size()) != equal.table.values.rows()) {
    throw DataError(
        reader.path().string(), kEqualFarScenario,
        fmt::format("{} labels for {} rows", equal.table_scenario.size(), equal.table.values.rows()));
  }
  return equal;
}

}  // namespace

const std::vector<std::string>& detect_result_columns() {
  static const std::vector<std::string> names = {"detected", "time_to_detect_s", "offset_at_detection_m",
                                                 "max_undetected_offset_m", "false_alarms_before_onset"};
  return names;
}

const std::vector<std::string>& equal_false_alarm_summary_columns() {
  static const std::vector<std::string> names = {"target_per_hour",       "threshold",
                                                 "false_alarms_per_hour", "alarm_events",
                                                 "detection_rate",        "median_time_to_detect_s",
                                                 "detected_scenarios",    "false_alarms_per_hour_upper95"};
  return names;
}

const std::vector<std::string>& equal_false_alarm_table_columns() {
  static const std::vector<std::string> names = {"target_per_hour",
                                                 "threshold",
                                                 "detected",
                                                 "time_to_detect_s",
                                                 "offset_at_detection_m",
                                                 "max_undetected_offset_m",
                                                 "false_alarms_before_onset"};
  return names;
}

const std::vector<std::string>& onset_summary_columns() {
  static const std::vector<std::string> names = {"control",
                                                 "onsets",
                                                 "detected",
                                                 "detection_probability",
                                                 "detection_lower95",
                                                 "detection_upper95",
                                                 "caught_early",
                                                 "caught_early_probability",
                                                 "caught_early_lower95",
                                                 "caught_early_upper95",
                                                 "offset_at_detection_median_m",
                                                 "offset_at_detection_p90_m",
                                                 "time_to_detect_median_s",
                                                 "time_to_detect_p90_s",
                                                 "cross_track_rate_mps"};
  return names;
}

const std::vector<std::string>& smallest_drift_rate_columns() {
  static const std::vector<std::string> names = {"rate_point_mps",       "caught_early_probability",
                                                 "caught_early_lower95", "caught_early_upper95",
                                                 "rate_lower95_mps",     "rates_tried"};
  return names;
}

void write_detect_file(const std::filesystem::path& output, const DetectResult& result,
                       const Provenance& provenance) {
  Hdf5Writer writer(output);
  write_detectors(writer, result);
  for (std::size_t k = 0; k < result.scenarios.size(); ++k) {
    // As in attacks.h5: HDF5's metadata cache, walked by each dataset's flush, kept small.
    if (k > 0 && k % kScenariosPerCacheRelease == 0) writer.release_cached_metadata();
    write_scenario(writer, result.scenarios[k], result.detectors);
  }
  writer.write(kResultsTable, result.results.values,
               {"1,s,m,m,1", detect_result_columns(), "per (scenario, detector)"});
  writer.write(kResultsScenario, result.result_scenario, {"1", {}, "row labels"});
  writer.write(kResultsDetector, result.result_detector, {"1", {}, "row labels"});
  write_clean_and_roc(writer, result);
  if (result.equal_false_alarm) write_equal_false_alarm(writer, *result.equal_false_alarm);
  writer.create_group(kLatency);
  for (std::size_t d = 0; d < result.detectors.size(); ++d) {
    writer.set_attribute(kLatency, result.detectors[d].id + "_step_us_median", result.step_us_median[d]);
  }
  if (result.onsets) write_onsets(writer, *result.onsets);
  write_provenance(writer, provenance);
  writer.commit();
}

DetectResult read_detect_file(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  DetectResult result;
  for (const std::string& id : reader.strings_attribute(kDetectors, "names"))
    result.detectors.push_back(read_detector(reader, id));
  result.gyro_bias_radps = reader.number_attribute(kDetectors, "gyro_bias_radps");
  result.speed_scale = reader.number_attribute(kDetectors, "speed_scale");
  result.prediction_error_term_m = reader.number_attribute(kDetectors, "prediction_error_term_m");
  for (const std::string& id : reader.members(kScenarios))
    result.scenarios.push_back(read_scenario(reader, id, result.detectors));
  result.results = read_named_matrix(reader, kResultsTable);
  result.result_scenario = reader.read_strings(kResultsScenario);
  result.result_detector = reader.read_strings(kResultsDetector);
  const auto rows = static_cast<std::size_t>(result.results.values.rows());
  if (result.result_scenario.size() != rows || result.result_detector.size() != rows) {
    throw DataError(path.string(), "/results",
                    fmt::format("{} rows but {} scenario and {} detector labels", rows,
                                result.result_scenario.size(), result.result_detector.size()));
  }
  for (const DetectorRecord& detector : result.detectors) {
    const std::string clean = std::string(kClean) + "/" + detector.id;
    result.clean.push_back(
        {reader.number_attribute(clean, "clean_hours"), reader.integer_attribute(clean, "alarm_events"),
         reader.number_attribute(clean, "false_alarms_per_hour"),
         optional_number(reader, clean, "false_alarms_per_hour_upper95")
             .value_or(std::numeric_limits<double>::quiet_NaN()),
         reader.has(clean + "/by_speed") ? read_named_matrix(reader, clean + "/by_speed") : NamedMatrix{}});
    const std::string roc = std::string(kRoc) + "/" + detector.id;
    result.roc.push_back(reader.has(roc) ? std::optional<RocRecord>(read_roc(reader, roc)) : std::nullopt);
    result.step_us_median.push_back(reader.number_attribute(kLatency, detector.id + "_step_us_median"));
  }
  if (reader.has(kEqualFar)) result.equal_false_alarm = read_equal_false_alarm(reader);
  if (reader.has(kOnsets)) result.onsets = read_onsets(reader);
  return result;
}

}  // namespace gnssguard
