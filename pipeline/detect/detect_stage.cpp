// The detect stage: reading its inputs, compute_detection, and writing detect.h5 once.
#include "detect/detect_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

#include "align/align.hpp"
#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "detect/detection.hpp"
#include "detect/false_alarm_console.hpp"
#include "detect/gap_policy_for_model.hpp"
#include "schema/detect_file.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/model_file.hpp"

namespace gnssguard {
namespace {

/// attacks.h5's scenarios (keeping their group names), then every external trace ("trace_<n>").
std::vector<DetectionTrack> read_tracks(const std::filesystem::path& attacks_file, const std::vector<ExternalTrace>& traces,
                                        const std::vector<AlignedSegment>& segments) {
  std::vector<DetectionTrack> tracks;
  if (!attacks_file.empty()) {
    for (ScenarioTrack& scenario : read_attack_tracks(attacks_file, segments)) {
      std::string id = scenario.id;
      tracks.push_back({std::move(id), false, std::move(scenario)});
    }
  }
  std::size_t external = 0;
  for (const ExternalTrace& trace : traces) {
    for (ScenarioTrack& scenario : read_external_trace(trace, segments)) {
      tracks.push_back({fmt::format("trace_{}", external++), true, std::move(scenario)});
    }
  }
  if (tracks.empty()) throw ConfigError("", "detect --in attacks.h5 / --trace", "nothing to score: give attacks.h5 or an external trace");
  return tracks;
}

DetectionInputs read_detection_inputs(const DetectInputs& inputs, TrainedModel trained, const DetectOptions& options,
                                      const std::string& manifest_file) {
  const EvaluateThresholdTerms evaluation = read_evaluate_threshold_terms(inputs.evaluate);
  DetectionInputs data;
  data.trained = std::move(trained);
  data.segments = read_aligned_file(inputs.align);
  data.labels = read_label_file(inputs.label);
  data.prediction_error_term_m = evaluation.term_m(options.prediction_error);
  data.lstm_step_us_median = evaluation.step_latency_us_median;
  data.tracks = read_tracks(inputs.attacks, options.traces, data.segments);
  data.manifest_file = manifest_file;
  return data;
}

/// One line per scenario: each detector's time to detect, or miss.
void print_detections(const DetectResult& result) {
  const Eigen::Index detected = result.results.column_index("detected");
  const Eigen::Index time_s = result.results.column_index("time_to_detect_s");
  const std::size_t detectors = result.detectors.size();
  for (std::size_t k = 0; k < result.scenarios.size(); ++k) {
    std::string line = fmt::format("detect: {:<28}", result.scenarios[k].name);
    for (std::size_t d = 0; d < detectors; ++d) {
      const auto row = static_cast<Eigen::Index>(k * detectors + d);
      const std::string& id = result.detectors[d].id;
      line += result.results.values(row, detected) > 0.5 ? fmt::format(" {}:{:.1f}s", id, result.results.values(row, time_s))
                                                         : fmt::format(" {}:miss", id);
    }
    if (result.scenarios[k].control) line += "  (no-attack control: its alarms are false alarms)";
    std::cout << line << "\n";
  }
}

}  // namespace

DetectOptions DetectOptions::from_manifest(ManifestSection section) {
  DetectOptions options;
  options.detectors = section.strings("detectors", options.detectors, {"paper", "calibrated", "cusum", "displacement", "heading", "monitor"});
  options.gnss_error_m = section.number("gnss_error_m", options.gnss_error_m, 0.0, 1000.0);
  options.prediction_error = section.string("prediction_error", options.prediction_error, {"max", "p50", "p90", "p95", "p99", "p99_9"});
  options.calibrated_rules = section.strings("calibrated_rules", options.calibrated_rules);
  for (const auto& rule : options.calibrated_rules) parse_threshold_rule(rule, section.key_name("calibrated_rules"));
  options.cusum_drift_rule = section.string("cusum_drift_rule", options.cusum_drift_rule);
  parse_threshold_rule(options.cusum_drift_rule, section.key_name("cusum_drift_rule"));
  options.cusum_threshold_rule = section.string("cusum_threshold_rule", options.cusum_threshold_rule);
  parse_threshold_rule(options.cusum_threshold_rule, section.key_name("cusum_threshold_rule"));
  options.motion_threshold_rule = section.string("motion_threshold_rule", options.motion_threshold_rule);
  parse_threshold_rule(options.motion_threshold_rule, section.key_name("motion_threshold_rule"));
  options.window_s = section.number("window_s", options.window_s, 0.1, 60.0);
  options.gap_policy = section.string("gap_policy", options.gap_policy, {"skip", "scale_prediction", "as_is"});
  if (section.has("false_alarms_per_hour")) {
    options.false_alarms_per_hour = section.number("false_alarms_per_hour", 1.0, 1e-9, 1e9);
    // A designed rate replaces these rules: both at once would leave the reader guessing which set a threshold.
    for (const char* rule_key : {"calibrated_rules", "cusum_threshold_rule", "motion_threshold_rule"}) {
      if (section.has(rule_key)) {
        throw ConfigError(section.file(), section.key_name(rule_key), "a threshold rule and false_alarms_per_hour exclude each other: remove one");
      }
    }
  }
  options.tail_base_percentile = section.number("tail_base_percentile", options.tail_base_percentile, 50.0, 99.99);
  options.noise_learning = section.string("noise_learning", options.noise_learning, {"training", "drive"});
  options.drive_learning_moving_s = section.number("drive_learning_moving_s", options.drive_learning_moving_s, 1.0, 3600.0);
  options.drive_learning_segments = static_cast<int>(section.integer("drive_learning_segments", options.drive_learning_segments, 1, 1000));
  options.threshold_learning = section.string("threshold_learning", options.threshold_learning, {"none", "car"});
  if (options.threshold_learning == "car" && !options.false_alarms_per_hour) {
    throw ConfigError(section.file(), section.key_name("threshold_learning"), "\"car\" learns each car's tail at the designed rate: set false_alarms_per_hour");
  }
  options.monitor_cusum_drift_k = section.number("monitor_cusum_drift_k", options.monitor_cusum_drift_k, 0.05, 5.0);
  if (section.has("gap_policy")) options.gap_policy_key = section.key_name("gap_policy");
  options.roc_points = static_cast<int>(section.integer("roc_points", options.roc_points, 2, 10000));
  options.equal_false_alarm_per_hour = section.numbers("equal_false_alarm_per_hour", options.equal_false_alarm_per_hour, 0.0, 1e9);
  for (ManifestSection table : section.tables("trace")) {
    ExternalTrace trace;
    if (!table.has("file")) throw ConfigError(table.file(), table.key_name("file"), "a [[detect.trace]] needs file = \"<route .kml/.gpx/.csv or attacks-layout .h5>\"");
    trace.file = resolve_manifest_path(table.string("file", ""), table.file());
    if (table.has("segment")) trace.segment = static_cast<std::size_t>(table.integer("segment", 0, 0));
    if (table.has("onset_s")) trace.onset_s = table.number("onset_s", 0.0, 0.0);
    trace.name = table.string("name", "");
    table.finish();
    options.traces.push_back(std::move(trace));
  }
  section.finish();
  return options;
}

void run_detect(const DetectInputs& inputs, const std::filesystem::path& output, const DetectOptions& options,
                const Provenance& provenance, const std::string& manifest_file) {
  // The model first: settings that contradict it are reported before any other input is read.
  TrainedModel trained = read_model_file(inputs.model);
  const ModelSettingsSource source{manifest_file, options.gap_policy_key, inputs.model.string()};
  check_features_spoofer_cannot_control(trained.feature_names, source);
  DetectOptions resolved = options;
  resolved.gap_policy = gap_policy_for_model(options.gap_policy, trained.feature_names, source);
  const DetectResult result =
      compute_detection(read_detection_inputs(inputs, std::move(trained), resolved, manifest_file), resolved);
  write_detect_file(output, result, provenance);
  print_detections(result);
  std::cout << clean_false_alarm_lines(result) << equal_false_alarm_lines(result);
}

}  // namespace gnssguard
