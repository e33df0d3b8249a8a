// The detect stage: reading its inputs, compute_detection, and writing detect.h5 once.
#include "detection/evaluation/detect_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <utility>

#include "align/align.hpp"
#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "detection/evaluation/detection.hpp"
#include "detection/evaluation/false_alarm_console.hpp"
#include "detection/evaluation/gap_policy_for_model.hpp"
#include "detection/evaluation/onset_summary.hpp"
#include "detection/evaluation/route_runs.hpp"
#include "schema/detect_file.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/model_file.hpp"

namespace gnssguard {
namespace {

/// attacks.h5's scenarios (keeping their group names), then every external trace ("trace_<n>").
std::vector<DetectionTrack> read_tracks(const std::filesystem::path& attacks_file,
                                        const std::vector<ExternalTrace>& traces,
                                        const std::vector<AlignedSegment>& segments,
                                        const std::string& manifest_file) {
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
  if (tracks.empty()) {
    throw ConfigError(manifest_file, "detect --in attacks.h5 / --trace",
                      "nothing to score: give attacks.h5 or an external trace");
  }
  return tracks;
}

DetectionInputs read_detection_inputs(const DetectInputs& inputs, TrainedModel trained,
                                      const DetectOptions& options, const std::string& manifest_file) {
  const EvaluateThresholdTerms evaluation = read_evaluate_threshold_terms(inputs.evaluate);
  DetectionInputs data;
  data.trained = std::move(trained);
  data.segments = read_aligned_file(inputs.align);
  data.labels = read_label_file(inputs.label);
  data.prediction_error_term_m = evaluation.term_m(options.thresholds.prediction_error);
  data.lstm_step_us_median = evaluation.step_latency_us_median;
  data.tracks = read_tracks(inputs.attacks, options.evaluation.traces, data.segments, manifest_file);
  data.manifest_file = manifest_file;
  return data;
}

/// One line per scenario: each detector's time to detect, or miss.
void print_detections(const DetectResult& result) {
  const Eigen::Index detected = result.results.column_index("detected");
  const Eigen::Index time_s = result.results.column_index("time_to_detect_s");
  const std::size_t detectors = result.detectors.size();
  for (std::size_t k = 0; k < result.scenarios.size(); ++k) {
    if (result.scenarios[k].draw >= 0) continue;  // drawn onsets: onset_summary_lines
    std::string line = fmt::format("detect: {:<28}", result.scenarios[k].name);
    for (std::size_t d = 0; d < detectors; ++d) {
      const auto row = static_cast<Eigen::Index>(k * detectors + d);
      const std::string& id = result.detectors[d].id;
      line += result.results.values(row, detected) > 0.5
                  ? fmt::format(" {}:{:.1f}s", id, result.results.values(row, time_s))
                  : fmt::format(" {}:miss", id);
    }
    if (result.scenarios[k].control) line += "  (no-attack control: its alarms are false alarms)";
    std::cout << line << "\n";
  }
}

}  // namespace

void run_detect(const DetectInputs& inputs, const std::filesystem::path& output, const DetectOptions& options,
                const Provenance& provenance, const std::string& manifest_file) {
  // The model first: settings that contradict it are reported before any other input is read.
  TrainedModel trained = read_model_file(inputs.model);
  const ModelSettingsSource source{manifest_file, options.residuals.gap_policy_key, inputs.model.string()};
  check_features_spoofer_cannot_control(trained.feature_names, source);
  DetectOptions resolved = options;
  resolved.residuals.gap_policy =
      gap_policy_for_model(options.residuals.gap_policy, trained.feature_names, source);
  DetectionInputs detection_inputs =
      read_detection_inputs(inputs, std::move(trained), resolved, manifest_file);
  if (resolved.monitor.monitor_continuity == MonitorContinuity::route) {
    const std::vector<AlignedSegment>& segments = detection_inputs.segments;
    std::cout << route_runs_line(
        route_runs(segments, split_ranges(detection_inputs.labels, segments.size()), kSplitTest), segments);
  }
  // The computation knows no file: a setting it rejects is the manifest's, anything else is about
  // the clean drives of align.h5 it calibrates and scores on.
  const DetectResult result = naming_file(inputs.align.string(), [&] {
    try {
      return compute_detection(std::move(detection_inputs), resolved);
    } catch (const ConfigError& error) {
      if (!error.file().empty()) throw;
      throw ConfigError(manifest_file, error.dataset(), error.reason());
    }
  });
  write_detect_file(output, result, provenance);
  print_detections(result);
  if (options.thresholds.threshold_learning == ThresholdLearning::car) {
    for (const DetectorRecord& detector : result.detectors)  // the car tail's factors, its fallbacks
      std::cout << fmt::format("detect: threshold of {}: {}\n", detector.id, detector.threshold_rule);
  }
  std::cout << clean_false_alarm_lines(result) << equal_false_alarm_lines(result)
            << onset_summary_lines(result);
}

}  // namespace gnssguard
