// The report's inputs as the report shows them, each file through its schema reader (schema/).
#include "report/report_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "core/error.hpp"
#include "schema/align_file.hpp"
#include "schema/attacks_file.hpp"
#include "schema/detect_file.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/label_file.hpp"
#include "schema/model_file.hpp"

namespace gnssguard::report {

const DetectorInfo* DetectData::detector(const std::string& name) const {
  for (const DetectorInfo& info : detectors) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

Eigen::Index DetectData::result_row(const std::string& scenario, const std::string& detector_name) const {
  for (std::size_t row = 0; row < result_scenarios.size() && row < result_detectors.size(); ++row) {
    if (result_scenarios[row] == scenario && result_detectors[row] == detector_name)
      return static_cast<Eigen::Index>(row);
  }
  return -1;
}

const InputFile& ReportData::input(const std::string& role) const {
  for (const InputFile& file : inputs) {
    if (file.role == role) return file;
  }
  // A section asking for a role the report's row lacks is a bug, not bad data.
  throw std::logic_error("the report has no input role " + role);
}

AlignData read_align_data(const std::filesystem::path& path) {
  AlignFileReader reader(path);
  AlignData data;
  for (const std::string& name : reader.segment_names()) {
    const AlignedSegment segment = reader.read_segment(name);
    data.segment_sources.push_back(segment.source);
    data.fixes += segment.fix_count();
  }
  data.gaps = static_cast<std::int64_t>(reader.summary_gaps());
  return data;
}

LabelData read_label_data(const std::filesystem::path& path) {
  LabelSet labels = read_label_file(path);
  LabelData data;
  data.target_step_m = std::move(labels.target_step_m);
  data.split = std::move(labels.split);
  data.gap_policy = read_label_settings(path).gap_policy;
  return data;
}

ModelData read_model_data(const std::filesystem::path& path) { return read_model_history(path); }

EvaluateData read_evaluate_data(const std::filesystem::path& path) {
  const EvaluateResult result = read_evaluate_file(path);
  EvaluateData data;
  for (const SplitEvaluationRecord& split : result.splits) {
    data.predictions[split.name] = {split.target_step_m, split.predicted_step_m, split.abs_error_m};
    data.metrics[split.name] = split.metrics;
    data.histograms[split.name] = {split.histogram_bin_edges_m, split.histogram_counts};
    NamedTable terms = split.threshold_terms;
    terms.row_names = {"lstm"};
    data.threshold_terms[split.name] = std::move(terms);
  }
  if (result.seed_spread) {
    data.seed_metrics = result.seed_spread->metrics;
    data.seed_metrics->row_names.clear();
    for (const std::int64_t seed : result.seed_spread->seeds) {
      data.seed_metrics->row_names.push_back(fmt::format("{}", seed));
    }
    data.seed_summary = result.seed_spread->summary;
  }
  data.primary_split = result.primary_split;
  data.rmse_formula = result.rmse_formula;
  data.can_speed_scale = result.can_speed_scale;
  data.step_latency_us_median = result.step_latency_us_median;
  return data;
}

AttacksData read_attacks_data(const std::filesystem::path& path) {
  AttacksContent content = read_attacks_file(path);
  AttacksData data;
  for (AttackScenarioRecord& record : content.scenarios) {
    data.scenario_ids.push_back(record.id);
    data.scenarios.push_back({record.name, record.type, record.segment, record.onset_s, record.duration_s,
                              record.onset_fix, std::move(record.t_boot_s), std::move(record.true_lat_deg),
                              std::move(record.true_lon_deg), std::move(record.spoofed_lat_deg),
                              std::move(record.spoofed_lon_deg), std::move(record.attacked),
                              std::move(record.offset_m), record.draw});
  }
  return data;
}

namespace {

/// The speed bins with scores: each bin's middle (m/s) and its p99 and max score ratios.
void add_scores_by_speed(const NamedMatrix& by_speed, DetectorInfo& info) {
  if (by_speed.values.rows() == 0) return;
  const Eigen::VectorXd fixes = by_speed.column("fixes"), low = by_speed.column("speed_low_mps"),
                        high = by_speed.column("speed_high_mps"),
                        bin_p99 = by_speed.column("p99_score_ratio"),
                        bin_max = by_speed.column("max_score_ratio");
  std::vector<double> mid, p99, max;
  for (Eigen::Index b = 0; b < fixes.size(); ++b) {
    if (!(fixes[b] > 0)) continue;
    mid.push_back(0.5 * (low[b] + high[b]));
    p99.push_back(bin_p99[b]);
    max.push_back(bin_max[b]);
  }
  info.by_speed_mps = Eigen::Map<const Eigen::VectorXd>(mid.data(), static_cast<Eigen::Index>(mid.size()));
  info.by_speed_p99_ratio =
      Eigen::Map<const Eigen::VectorXd>(p99.data(), static_cast<Eigen::Index>(p99.size()));
  info.by_speed_max_ratio =
      Eigen::Map<const Eigen::VectorXd>(max.data(), static_cast<Eigen::Index>(max.size()));
}

DetectorInfo detector_info(const DetectResult& result, std::size_t d) {
  const DetectorRecord& detector = result.detectors[d];
  const CleanFalseAlarms& clean = result.clean[d];
  DetectorInfo info;
  info.name = detector.id;
  info.threshold = detector.threshold;
  info.threshold_rule = detector.threshold_rule;
  info.units = detector.units;
  info.description = detector.description;
  info.false_alarms_per_hour = clean.false_alarms_per_hour;
  info.clean_hours = clean.clean_hours;
  info.alarm_events = static_cast<double>(clean.alarm_events);
  info.false_alarms_per_hour_upper95 = clean.false_alarms_per_hour_upper95;
  info.designed_false_alarms_per_hour = detector.designed_false_alarms_per_hour;
  if (const std::optional<RocRecord>& roc = result.roc[d]) {
    info.roc_false_alarm_rate = roc->false_alarm_rate;
    info.roc_detection_probability = roc->detection_probability;
    info.auc = roc->auc;
  }
  info.step_us_median = result.step_us_median[d];
  add_scores_by_speed(clean.by_speed, info);
  return info;
}

}  // namespace

DetectData read_detect_data(const std::filesystem::path& path) {
  const DetectResult result = read_detect_file(path);
  DetectData data;
  for (std::size_t d = 0; d < result.detectors.size(); ++d) {
    data.detectors.push_back(detector_info(result, d));
  }
  for (const ScenarioRecord& scenario : result.scenarios) {
    if (scenario.draw >= 0) {  // shown in the many-onset table, not one by one
      data.drawn_scenarios.insert(scenario.name);
      continue;
    }
    for (std::size_t d = 0; d < result.detectors.size(); ++d) {
      data.traces[scenario.id][result.detectors[d].id] = {scenario.detectors[d].score,
                                                          scenario.detectors[d].alarm};
    }
    if (scenario.control) data.control_scenarios.push_back(scenario.name);
    if (scenario.external) {
      data.external_scenarios.push_back(
          {scenario.id, scenario.name, scenario.source, scenario.segment, scenario.onset_fix});
    }
  }
  if (result.equal_false_alarm) {
    data.equal_false_alarm =
        EqualFalseAlarmData{result.equal_false_alarm->summary, result.equal_false_alarm->clean_hours,
                            result.equal_false_alarm->resolution_per_hour};
  }
  data.results = result.results;
  for (Eigen::Index row = 0; row < data.results.values.rows(); ++row) {
    data.results.row_names.push_back(std::to_string(row));
  }
  data.result_scenarios = result.result_scenario;
  data.result_detectors = result.result_detector;
  data.onsets = result.onsets;
  return data;
}

}  // namespace gnssguard::report
