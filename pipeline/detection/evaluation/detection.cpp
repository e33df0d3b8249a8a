// Computing detect.h5's content from the clean drives and the spoofed tracks.
#include "detection/evaluation/detection.hpp"

#include <algorithm>
#include <utility>

#include "core/error.hpp"
#include "detection/evaluation/car_tail_learning.hpp"
#include "detection/evaluation/clean_drives.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "detection/evaluation/false_alarm_comparison.hpp"
#include "detection/evaluation/onset_summary.hpp"
#include "detection/evaluation/scenario_scoring.hpp"

namespace gnssguard {
namespace {

std::vector<ScenarioRun> scenario_runs(const std::vector<DetectionTrack>& tracks,
                                       const std::string& manifest_file) {
  std::vector<ScenarioRun> runs;
  for (const DetectionTrack& track : tracks) {
    ScenarioRun run;
    run.id = track.id;
    run.name = track.track.name;
    run.source = track.track.source;
    run.external = track.external;
    run.segment = track.track.segment;
    run.track = track.track.track;
    run.drawn = track.track.drawn;
    runs.push_back(std::move(run));
  }
  if (runs.empty()) {
    throw ConfigError(manifest_file, "detect --in attacks.h5 / --trace",
                      "nothing to score: give attacks.h5 or an external trace");
  }
  return runs;
}

std::vector<std::string> detector_ids(const std::vector<DetectorSpec>& specs) {
  std::vector<std::string> ids;
  for (const DetectorSpec& spec : specs) ids.push_back(spec.id);
  return ids;
}

std::vector<DetectorRecord> detector_records(const std::vector<DetectorSpec>& specs) {
  std::vector<DetectorRecord> records;
  for (const DetectorSpec& spec : specs) {
    records.push_back({spec.id, spec.threshold, spec.rule_text, spec.units, spec.description,
                       spec.drift_rule ? std::optional<double>(spec.cusum.drift_m) : std::nullopt,
                       spec.design.designed_false_alarms_per_hour});
  }
  return records;
}

/// The scenarios as detect.h5 holds them, and the per (scenario, detector) results table.
void add_scenario_results(DetectResult& result, const std::vector<ScenarioRun>& runs,
                          const std::vector<DetectorSpec>& specs, const CleanDrives& drives) {
  result.results.values.resize(static_cast<Eigen::Index>(runs.size() * specs.size()), 5);
  result.results.column_names = detect_result_columns();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const ScenarioRun& run = runs[k];
    ScenarioRecord record;
    record.id = run.id;
    record.name = run.name;
    record.source = run.source;
    record.external = run.external;
    record.control = run.control;
    record.draw = run.drawn ? run.drawn->draw : -1;
    record.segment = static_cast<std::int64_t>(run.segment);
    record.onset_fix = static_cast<std::int64_t>(run.track.onset_fix);
    record.spoofed_lat_deg = run.track.lat_deg;
    record.spoofed_lon_deg = run.track.lon_deg;
    record.attacked = run.track.attacked;
    record.predicted_step_m = drives.predicted[run.segment];
    record.gnss_step_m = run.gnss_step_m;
    for (std::size_t d = 0; d < specs.size(); ++d) {
      record.detectors.push_back({run.outputs[d].score, run.outputs[d].alarm});
      const AttackDetection& detection = run.detections[d];
      result.results.values.row(static_cast<Eigen::Index>(k * specs.size() + d))
          << (detection.detected ? 1.0 : 0.0),
          detection.time_to_detect_s, detection.offset_at_detection_m, detection.max_undetected_offset_m,
          static_cast<double>(detection.false_alarms_before_onset);
      result.result_scenario.push_back(run.name);
      result.result_detector.push_back(specs[d].id);
    }
    result.scenarios.push_back(std::move(record));
  }
}

}  // namespace

DetectResult compute_detection(DetectionInputs inputs, const DetectOptions& options) {
  const CleanDrives drives = make_clean_drives(inputs.trained, std::move(inputs.segments), inputs.labels,
                                               inputs.prediction_error_term_m, options, inputs.manifest_file);
  inputs.labels = LabelSet();  // the drives hold the split ranges: the whole label table is not needed
  std::vector<DetectorSpec> specs = detector_specs(options, drives.gamma_term_m);
  calibrate_on_validation(specs, drives, options);
  if (options.thresholds.threshold_learning == ThresholdLearning::car) {
    std::vector<std::size_t> attacked_segments;  // whose cars' earlier drives [detect.poisoning] spoofs
    for (const DetectionTrack& track : inputs.tracks) {
      if (!track.external) attacked_segments.push_back(track.track.segment);
    }
    learn_car_tails(specs, drives, options, attacked_segments);
  }
  std::vector<ScenarioRun> runs = scenario_runs(inputs.tracks, inputs.manifest_file);
  score_scenarios(runs, specs, drives, options);
  const std::vector<double> seconds_per_fix = detector_seconds_per_fix(specs, drives, options);

  DetectResult result;
  result.detectors = detector_records(specs);
  result.gyro_bias_radps = drives.motion.gyro_bias_radps;
  result.speed_scale = drives.motion.speed_scale;
  result.prediction_error_term_m = drives.gamma_term_m;
  add_scenario_results(result, runs, specs, drives);
  std::vector<CleanTestRun> tests;
  for (std::size_t d = 0; d < specs.size(); ++d) {
    tests.push_back(run_on_clean_test(specs[d], drives, options));
    result.clean.push_back(clean_false_alarms(tests.back(), specs[d].threshold));
    const bool has_roc =
        !tests.back().scores.empty() &&
        std::any_of(runs.begin(), runs.end(), [](const ScenarioRun& run) { return !run.control; });
    result.roc.push_back(
        has_roc ? std::optional<RocRecord>(roc_record(tests.back(), runs, d, options.evaluation.roc_points))
                : std::nullopt);
    result.step_us_median.push_back(seconds_per_fix[d] * 1e6 +
                                    (specs[d].uses_lstm() ? inputs.lstm_step_us_median : 0.0));
  }
  result.equal_false_alarm =
      equal_false_alarm(specs, tests, runs, drives, options.evaluation.equal_false_alarm_per_hour);
  std::vector<std::string> sources;
  for (const AlignedSegment& segment : drives.segments) sources.push_back(segment.source);
  result.onsets =
      summarise_onsets(runs, detector_ids(specs), sources, options.evaluation.caught_before_offset_m);
  return result;
}

}  // namespace gnssguard
