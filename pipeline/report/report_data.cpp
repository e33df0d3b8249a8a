// Reading the report's inputs with Hdf5Reader, path by path as docs/hdf5-schema.md lists them.
#include "report/report_data.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "io/hdf5_reader.hpp"
#include "schema/align_file.hpp"
#include "schema/attacks_file.hpp"
#include "schema/detect_file.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/label_file.hpp"
#include "schema/model_file.hpp"

namespace gnssguard::report {
namespace {

std::optional<double> optional_number(const Hdf5Reader& reader, const std::string& object, const std::string& name) {
  if (!reader.has(object)) return std::nullopt;
  try {
    return reader.number_attribute(object, name);
  } catch (const DataError&) {
    return std::nullopt;  // absent attribute: the figure or table cell that needs it says so
  }
}

std::string optional_string(const Hdf5Reader& reader, const std::string& object, const std::string& name) {
  if (!reader.has(object)) return {};
  return reader.optional_string_attribute(object, name).value_or("");
}

/// A named matrix whose rows, without a row-name dataset, are numbered for the tables.
NamedTable read_named_table(const Hdf5Reader& reader, const std::string& path, const std::string& rows_path) {
  NamedTable table = gnssguard::read_named_matrix(reader, path, rows_path);
  if (rows_path.empty()) {
    for (Eigen::Index row = 0; row < table.values.rows(); ++row) table.row_names.push_back(std::to_string(row));
  }
  return table;
}

}  // namespace

const DetectorInfo* DetectData::detector(const std::string& name) const {
  for (const DetectorInfo& info : detectors) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

Eigen::Index DetectData::result_row(const std::string& scenario, const std::string& detector_name) const {
  for (std::size_t row = 0; row < result_scenarios.size() && row < result_detectors.size(); ++row) {
    if (result_scenarios[row] == scenario && result_detectors[row] == detector_name) return static_cast<Eigen::Index>(row);
  }
  return -1;
}

const InputFile& ReportData::input(const std::string& role) const {
  for (const InputFile& file : inputs) {
    if (file.role == role) return file;
  }
  throw DataError("", role, "no such report input role");
}

AlignData read_align_data(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  AlignData data;
  for (const std::string& segment : reader.members(align_file::kSegments)) {
    const std::string group = std::string(align_file::kSegments) + "/" + segment;
    data.segment_sources.push_back(reader.string_attribute(group, "source"));
    data.fixes += reader.read_vector(group + "/" + align_file::kLatDeg).size();
  }
  data.gaps = static_cast<std::int64_t>(optional_number(reader, align_file::kSummary, "gaps").value_or(0.0));
  return data;
}

LabelData read_label_data(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  LabelData data;
  data.target_step_m = reader.read_vector(label_file::kTargetStepM);
  data.split = reader.read_int64(label_file::kSplit, data.target_step_m.size());
  data.gap_policy = optional_string(reader, label_file::kSummary, "gap_policy");
  return data;
}

ModelData read_model_data(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  ModelData data;
  data.train_loss = reader.read_vector(model_file::kTrainLoss);
  data.validation_loss = reader.read_vector(model_file::kValidationLoss);
  data.loss_name = optional_string(reader, model_file::kTraining, "loss");
  data.best_epoch = static_cast<std::int64_t>(optional_number(reader, model_file::kTraining, "best_epoch").value_or(-1.0));
  if (reader.has(model_file::kSearchObjective)) {
    SearchTrace search;
    search.objective = reader.read_vector(model_file::kSearchObjective);
    search.objective_name = optional_string(reader, model_file::kSearch, "objective");
    search.algorithm = optional_string(reader, model_file::kSearch, "algorithm");
    search.best_trial = static_cast<std::int64_t>(optional_number(reader, model_file::kSearch, "best_trial").value_or(-1.0));
    data.search = std::move(search);
  }
  return data;
}

namespace {

void read_evaluate_splits(const Hdf5Reader& reader, EvaluateData& data) {
  if (reader.has(evaluate_file::kPredictions)) {
    for (const std::string& split : reader.members(evaluate_file::kPredictions)) {
      const std::string group = "/predictions/" + split;
      SplitPredictions predictions;
      predictions.target_step_m = reader.read_vector(group + "/target_step_m");
      const Eigen::Index n = predictions.target_step_m.size();
      predictions.predicted_step_m = reader.read_vector(group + "/predicted_step_m", n);
      predictions.abs_error_m = reader.read_vector(group + "/abs_error_m", n);
      data.predictions[split] = std::move(predictions);
    }
  }
  if (reader.has(evaluate_file::kMetrics)) {
    for (const std::string& name : reader.members(evaluate_file::kMetrics)) {
      if (name.ends_with("_methods")) continue;
      data.metrics[name] = read_named_table(reader, "/metrics/" + name, "/metrics/" + name + "_methods");
    }
  }
  if (reader.has(evaluate_file::kHistogram)) {
    for (const std::string& split : reader.members(evaluate_file::kHistogram)) {
      Histogram histogram;
      histogram.bin_edges_m = reader.read_vector("/histogram/" + split + "/bin_edges_m");
      histogram.counts = reader.read_vector("/histogram/" + split + "/counts", histogram.bin_edges_m.size() - 1);
      data.histograms[split] = std::move(histogram);
    }
  }
  if (reader.has(evaluate_file::kThresholdTerms)) {
    for (const std::string& split : reader.members(evaluate_file::kThresholdTerms)) {
      const std::string path = "/threshold_terms/" + split;
      NamedTable terms;
      const Eigen::VectorXd values = reader.read_vector(path);
      terms.column_names = reader.strings_attribute(path, "names");
      if (static_cast<Eigen::Index>(terms.column_names.size()) != values.size()) {
        throw DataError(reader.path().string(), path, fmt::format("names attribute has {} entries, dataset has {} values",
                                                                  terms.column_names.size(), values.size()));
      }
      terms.row_names = {"lstm"};
      terms.values = values.transpose();
      data.threshold_terms[split] = std::move(terms);
    }
  }
}

}  // namespace

EvaluateData read_evaluate_data(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  EvaluateData data;
  read_evaluate_splits(reader, data);
  if (reader.has(evaluate_file::kSeedMetrics)) {
    data.seed_metrics = read_named_table(reader, evaluate_file::kSeedMetrics, "");
    const Eigen::VectorXd seeds = reader.read_vector(evaluate_file::kSeedSeed, data.seed_metrics->values.rows());
    for (Eigen::Index row = 0; row < seeds.size(); ++row) {
      data.seed_metrics->row_names[static_cast<std::size_t>(row)] = fmt::format("{}", static_cast<std::int64_t>(seeds(row)));
    }
  }
  if (reader.has(evaluate_file::kSeedSummary)) data.seed_summary = read_named_table(reader, evaluate_file::kSeedSummary, evaluate_file::kSeedSummaryRows);
  if (reader.has("/dt_feature/metrics")) data.dt_feature_metrics = read_named_table(reader, "/dt_feature/metrics", "");
  data.primary_split = optional_string(reader, "/", "primary_split");
  data.rmse_formula = optional_string(reader, "/", "rmse_formula");
  data.can_speed_scale = optional_number(reader, "/", "can_speed_scale");
  data.step_latency_us_median = optional_number(reader, "/", "step_latency_us_median");
  return data;
}

AttacksData read_attacks_data(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  AttacksData data;
  for (const std::string& id : reader.members(attacks_file::kScenarios)) {
    const std::string group = attack_scenario_path(id);
    AttackScenario scenario;
    scenario.name = reader.string_attribute(group, "name");
    scenario.type = optional_string(reader, group, "type");
    scenario.segment = static_cast<std::int64_t>(optional_number(reader, group, "segment").value_or(0.0));
    scenario.onset_s = reader.number_attribute(group, "onset_s");
    scenario.duration_s = optional_number(reader, group, "duration_s").value_or(0.0);
    scenario.onset_fix = static_cast<std::int64_t>(reader.number_attribute(group, "onset_fix"));
    scenario.t_boot_s = reader.read_vector(attack_scenario_path(id, attacks_file::kTBootS));
    const Eigen::Index n = scenario.t_boot_s.size();
    scenario.true_lat_deg = reader.read_vector(attack_scenario_path(id, attacks_file::kTrueLatDeg), n);
    scenario.true_lon_deg = reader.read_vector(attack_scenario_path(id, attacks_file::kTrueLonDeg), n);
    scenario.spoofed_lat_deg = reader.read_vector(attack_scenario_path(id, attacks_file::kSpoofedLatDeg), n);
    scenario.spoofed_lon_deg = reader.read_vector(attack_scenario_path(id, attacks_file::kSpoofedLonDeg), n);
    scenario.attacked = reader.read_uint8(attack_scenario_path(id, attacks_file::kAttacked), n);
    scenario.offset_m = reader.read_vector(attack_scenario_path(id, attacks_file::kOffsetM), n);
    data.scenario_ids.push_back(id);
    data.scenarios.push_back(std::move(scenario));
  }
  return data;
}

namespace {

DetectorInfo read_detector_info(const Hdf5Reader& reader, const std::string& name) {
  const std::string group = "/detectors/" + name;
  DetectorInfo info;
  info.name = name;
  info.threshold = reader.number_attribute(group, "threshold");
  info.threshold_rule = optional_string(reader, group, "threshold_rule");
  info.units = optional_string(reader, group, "units");
  info.description = optional_string(reader, group, "description");
  info.false_alarms_per_hour = optional_number(reader, "/clean/" + name, "false_alarms_per_hour");
  info.clean_hours = optional_number(reader, "/clean/" + name, "clean_hours");
  info.alarm_events = optional_number(reader, "/clean/" + name, "alarm_events");
  info.false_alarms_per_hour_upper95 = optional_number(reader, "/clean/" + name, "false_alarms_per_hour_upper95");
  info.designed_false_alarms_per_hour = optional_number(reader, group, "designed_false_alarms_per_hour");
  const std::string roc = "/roc/" + name;
  if (reader.has(roc + "/false_alarm_rate")) {
    info.roc_false_alarm_rate = reader.read_vector(roc + "/false_alarm_rate");
    info.roc_detection_probability = reader.read_vector(roc + "/detection_probability", info.roc_false_alarm_rate.size());
    info.auc = optional_number(reader, roc, "auc");
  }
  info.step_us_median = optional_number(reader, detect_file::kLatency, name + "_step_us_median");
  if (reader.has("/clean/" + name + "/by_speed")) {
    const NamedMatrix by_speed = read_named_matrix(reader, "/clean/" + name + "/by_speed");
    const Eigen::VectorXd fixes = by_speed.column("fixes"), low = by_speed.column("speed_low_mps"),
                          high = by_speed.column("speed_high_mps"), bin_p99 = by_speed.column("p99_score_ratio"),
                          bin_max = by_speed.column("max_score_ratio");
    std::vector<double> mid, p99, max;
    for (Eigen::Index b = 0; b < fixes.size(); ++b) {
      if (!(fixes[b] > 0)) continue;
      mid.push_back(0.5 * (low[b] + high[b]));
      p99.push_back(bin_p99[b]);
      max.push_back(bin_max[b]);
    }
    info.by_speed_mps = Eigen::Map<const Eigen::VectorXd>(mid.data(), static_cast<Eigen::Index>(mid.size()));
    info.by_speed_p99_ratio = Eigen::Map<const Eigen::VectorXd>(p99.data(), static_cast<Eigen::Index>(p99.size()));
    info.by_speed_max_ratio = Eigen::Map<const Eigen::VectorXd>(max.data(), static_cast<Eigen::Index>(max.size()));
  }
  return info;
}

}  // namespace

DetectData read_detect_data(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  DetectData data;
  for (const std::string& name : reader.strings_attribute(detect_file::kDetectors, "names")) {
    data.detectors.push_back(read_detector_info(reader, name));
  }
  if (reader.has(detect_file::kScenarios)) {
    for (const std::string& id : reader.members(detect_file::kScenarios)) {
      for (const DetectorInfo& info : data.detectors) {
        const std::string group = "/scenarios/" + id + "/" + info.name;
        if (!reader.has(group + "/score")) continue;
        DetectorTrace trace;
        trace.score = reader.read_vector(group + "/score");
        trace.alarm = reader.read_uint8(group + "/alarm", trace.score.size());
        data.traces[id][info.name] = std::move(trace);
      }
      const std::string group = "/scenarios/" + id;
      if (optional_number(reader, group, "control").value_or(0.0) != 0.0) data.control_scenarios.push_back(optional_string(reader, group, "name"));
      if (optional_number(reader, group, "external").value_or(0.0) != 0.0) {
        data.external_scenarios.push_back({id, optional_string(reader, group, "name"), optional_string(reader, group, "source"),
                                           reader.integer_attribute(group, "segment"), reader.integer_attribute(group, "onset_fix")});
      }
    }
  }
  if (reader.has(detect_file::kEqualFarSummary)) {
    EqualFalseAlarmData equal;
    equal.summary = read_named_table(reader, detect_file::kEqualFarSummary, detect_file::kEqualFarSummaryDetector);
    equal.clean_hours = reader.number_attribute(detect_file::kEqualFar, "clean_hours");
    equal.resolution_per_hour = reader.number_attribute(detect_file::kEqualFar, "resolution_per_hour");
    data.equal_false_alarm = std::move(equal);
  }
  if (reader.has(detect_file::kResultsTable)) {
    data.results = read_named_table(reader, detect_file::kResultsTable, "");
    data.result_scenarios = reader.read_strings(detect_file::kResultsScenario);
    data.result_detectors = reader.read_strings(detect_file::kResultsDetector);
    const auto rows = static_cast<std::size_t>(data.results.values.rows());
    if (data.result_scenarios.size() != rows || data.result_detectors.size() != rows) {
      throw DataError(path.string(), "/results", fmt::format("{} rows but {} scenario and {} detector labels", rows,
                                                              data.result_scenarios.size(), data.result_detectors.size()));
    }
  }
  return data;
}

}  // namespace gnssguard::report
