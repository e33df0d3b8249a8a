// Wiring detectors to the pipeline's files: predictions at every fix, thresholds calibrated on
// clean validation fixes, attacks scored, false alarms on clean test fixes, ROC, latency.
#include "detect/detect_stage.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>

#include "align/align.hpp"
#include "attack/scenario.hpp"
#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "detect/detector.hpp"
#include "detect/metrics.hpp"
#include "detect/motion_detector.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "label/label.hpp"
#include "model/lstm_predictor.hpp"
#include "predictor/predictor_data.hpp"
#include "predictor/train_stage.hpp"

namespace gnssguard {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class DetectorKind { paper, calibrated, cusum, displacement, heading };

struct DetectorSpec {
  std::string id;
  DetectorKind kind;
  std::string rule_text;
  std::string units;
  std::string description;
  double threshold = kInfinity;
  CusumOptions cusum;
};

struct FixRange {
  Eigen::Index begin = -1;
  Eigen::Index end = -1;  ///< one past the last
  bool empty() const { return begin < 0 || end <= begin; }
};

Eigen::VectorXd predict_segment_steps(const TrainedModel& trained, const AlignedSegment& segment, const std::string& manifest_file) {
  const Eigen::MatrixXf scaled = normalize_features(feature_matrix(segment, trained.feature_names, manifest_file),
                                                    trained.normalization_min, trained.normalization_max);
  const int window = trained.model.config.window;
  const auto features = static_cast<Eigen::Index>(scaled.cols());
  Eigen::VectorXd predicted = Eigen::VectorXd::Constant(segment.fix_count(), kNaN);
  const Eigen::Index samples = segment.fix_count() - window + 1;
  if (samples <= 0) return predicted;
  Eigen::MatrixXf inputs(samples, window * features);
  for (Eigen::Index k = 0; k < samples; ++k) {
    for (int step = 0; step < window; ++step) inputs.row(k).segment(step * features, features) = scaled.row(k + step);
  }
  const Eigen::VectorXf output = predict(trained.model, inputs);
  for (Eigen::Index k = 0; k < samples; ++k) predicted[k + window - 1] = static_cast<double>(output[k]);
  return predicted;
}

/// Fix range of each split in each segment, from label.h5's (segment, fix_index, split).
std::vector<std::vector<FixRange>> split_ranges(const LabelSet& labels, std::size_t segment_count) {
  std::vector<std::vector<FixRange>> ranges(segment_count, std::vector<FixRange>(3));
  for (Eigen::Index i = 0; i < labels.size(); ++i) {
    const auto segment = static_cast<std::size_t>(labels.segment[static_cast<std::size_t>(i)]);
    const auto split = static_cast<std::size_t>(labels.split[static_cast<std::size_t>(i)]);
    if (segment >= segment_count || split > 2) continue;
    FixRange& range = ranges[segment][split];
    const Eigen::Index fix = labels.fix_index[static_cast<std::size_t>(i)];
    if (range.begin < 0) range.begin = fix;
    range.end = fix + 2;  // the step ends at the next fix, where its residual is stored
  }
  return ranges;
}

Eigen::VectorXd scores_in(const Eigen::VectorXd& score, const FixRange& range) {
  const Eigen::Index end = std::min(range.end, score.size());
  return range.empty() || end <= range.begin ? Eigen::VectorXd() : Eigen::VectorXd(score.segment(range.begin, end - range.begin));
}

Eigen::VectorXd concatenate(const std::vector<Eigen::VectorXd>& parts) {
  Eigen::Index total = 0;
  for (const auto& part : parts) total += part.size();
  Eigen::VectorXd all(total);
  Eigen::Index at = 0;
  for (const auto& part : parts) {
    all.segment(at, part.size()) = part;
    at += part.size();
  }
  return all;
}

DetectorOutput run_one(const DetectorSpec& spec, const DetectorInput& input, const DetectOptions& options,
                       const MotionOptions& motion, double gamma_term_m) {
  StepResidualOptions steps;
  steps.gap_policy = parse_gap_policy(options.gap_policy, "detect.gap_policy");
  switch (spec.kind) {
    case DetectorKind::paper: {
      PaperDetectorOptions paper;
      paper.gnss_error_m = options.gnss_error_m;
      paper.prediction_error_m = gamma_term_m;
      paper.steps = steps;
      return run_paper_detector(input, paper);
    }
    case DetectorKind::calibrated: return run_calibrated_detector(input, steps, spec.threshold);
    case DetectorKind::cusum: {
      CusumOptions cusum = spec.cusum;
      cusum.steps = steps;
      cusum.threshold_m = spec.threshold;
      return run_cusum_detector(input, cusum);
    }
    case DetectorKind::displacement: return run_displacement_detector(input, motion, spec.threshold);
    case DetectorKind::heading: return run_heading_detector(input, motion, spec.threshold);
  }
  return {};
}

std::string rule_id(const std::string& rule) {
  std::string id = rule;
  for (const auto& [from, to] : {std::pair{"percentile:", "p"}, std::pair{"*", "x"}, std::pair{".", "_"}}) {
    for (std::size_t at = id.find(from); at != std::string::npos; at = id.find(from)) id.replace(at, std::string(from).size(), to);
  }
  return id;
}


/// Everything the detectors need about the clean drives: predictions, detector inputs, the split
/// ranges and the motion-model constants, and gamma's prediction-error term.
struct CleanDrives {
  std::vector<AlignedSegment> segments;
  std::vector<std::vector<FixRange>> ranges;  ///< [segment][split]
  std::vector<Eigen::VectorXd> predicted;     ///< LSTM step per fix of each segment
  std::vector<DetectorInput> inputs;          ///< the clean fixes with their sensors
  MotionOptions motion;
  double gamma_term_m = 0.0;
};

/// One spoofed track and what every detector made of it.
struct ScenarioRun {
  std::string id;    ///< group name under /scenarios in detect.h5
  std::string name;
  std::string source;     ///< attacks.h5 or the external trace file
  bool external = false;  ///< from a trace, not from attacks.h5
  SpoofedTrack track;
  std::size_t segment = 0;
  std::vector<DetectorOutput> outputs;  ///< one per detector spec
  std::vector<AttackDetection> detections;
  Eigen::VectorXd gnss_step_m;
};

/// A detector's scores on the clean test fixes of every segment that has some.
struct CleanTestRun {
  std::vector<std::vector<std::uint8_t>> alarms;
  std::vector<CleanScores> scores;  ///< with each stretch's duration
  double hours() const {
    double total = 0.0;
    for (const CleanScores& stretch : scores) total += stretch.duration_s / 3600.0;
    return total;
  }
};

double prediction_error_term_m(const Hdf5Reader& evaluate, const DetectOptions& options) {
  const std::string term_path = evaluate.has("/threshold_terms/validation") ? "/threshold_terms/validation" : "/threshold_terms/test";
  const Eigen::VectorXd terms = evaluate.read_vector(term_path);
  const std::vector<std::string> term_names = evaluate.strings_attribute(term_path, "names");
  const auto term_index = std::find(term_names.begin(), term_names.end(), options.prediction_error) - term_names.begin();
  if (term_index >= terms.size()) throw DataError(evaluate.path().string(), term_path, fmt::format("no threshold term \"{}\"", options.prediction_error));
  return terms[term_index];
}

/// Motion model constants from the trusted (training) stretch of the first segment that has one.
MotionOptions fit_motion_model(const CleanDrives& drives, const DetectOptions& options) {
  MotionOptions motion;
  motion.window_s = options.window_s;
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    const FixRange& train = drives.ranges[s][kSplitTrain];
    if (train.empty()) continue;
    const Eigen::Index last = std::min(train.end, drives.segments[s].fix_count()) - 1;
    motion.speed_scale = fit_speed_scale(drives.inputs[s], train.begin, last);
    if (drives.inputs[s].has_gyro()) motion.gyro_bias_radps = estimate_gyro_bias_radps(drives.inputs[s], motion, train.begin, last);
    break;
  }
  return motion;
}

CleanDrives read_clean_drives(const DetectInputs& inputs, const Hdf5Reader& evaluate, const DetectOptions& options,
                              const std::string& manifest_file) {
  const TrainedModel trained = read_model_file(inputs.model);
  CleanDrives drives;
  drives.segments = read_aligned_file(inputs.align);
  drives.ranges = split_ranges(read_label_file(inputs.label), drives.segments.size());
  drives.gamma_term_m = prediction_error_term_m(evaluate, options);
  // Predictions depend on CAN/IMU only, so spoofing does not change them: one per segment serves all.
  drives.predicted.resize(drives.segments.size());
  drives.inputs.resize(drives.segments.size());
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    drives.predicted[s] = predict_segment_steps(trained, drives.segments[s], manifest_file);
    drives.inputs[s] = make_detector_input(drives.segments[s], drives.segments[s].lat_deg, drives.segments[s].lon_deg, drives.predicted[s]);
  }
  drives.motion = fit_motion_model(drives, options);
  return drives;
}

std::vector<DetectorSpec> detector_specs(const DetectOptions& options, double gamma_term_m) {
  std::vector<DetectorSpec> specs;
  for (const std::string& name : options.detectors) {
    if (name == "paper") {
      specs.push_back({"paper", DetectorKind::paper, fmt::format("gnss_error_m {} + validation {}", options.gnss_error_m, options.prediction_error), "m",
                       "|GNSS step - predicted step| > gamma (Dasgupta et al. 2021)", options.gnss_error_m + gamma_term_m, {}});
    } else if (name == "calibrated") {
      for (const auto& rule : options.calibrated_rules) {
        specs.push_back({"calibrated_" + rule_id(rule), DetectorKind::calibrated, rule, "m", "paper residual, threshold from clean validation residuals", kInfinity, {}});
      }
    } else if (name == "cusum") {
      specs.push_back({"cusum", DetectorKind::cusum, options.cusum_drift_rule + " / " + options.cusum_threshold_rule, "m",
                       "one-sided CUSUM of |step residual| - k (Page 1954)", kInfinity, {}});
    } else if (name == "displacement") {
      specs.push_back({"displacement", DetectorKind::displacement, options.motion_threshold_rule, "m",
                       "GNSS displacement vector vs dead reckoning (CAN speed, gyro yaw) over window_s", kInfinity, {}});
    } else if (name == "heading") {
      specs.push_back({"heading", DetectorKind::heading, options.motion_threshold_rule, "deg",
                       "GNSS course change vs integrated gyro yaw over window_s", kInfinity, {}});
    }
  }
  return specs;
}

/// Sets every threshold (and CUSUM's drift k) from the detector's scores on the clean validation fixes.
void calibrate_on_validation(std::vector<DetectorSpec>& specs, const CleanDrives& drives, const DetectOptions& options) {
  auto validation_scores = [&](const DetectorSpec& spec) {
    std::vector<Eigen::VectorXd> parts;
    for (std::size_t s = 0; s < drives.segments.size(); ++s) {
      if (drives.ranges[s][kSplitValidation].empty()) continue;
      parts.push_back(scores_in(run_one(spec, drives.inputs[s], options, drives.motion, drives.gamma_term_m).score, drives.ranges[s][kSplitValidation]));
    }
    return concatenate(parts);
  };
  for (DetectorSpec& spec : specs) {
    if (spec.kind == DetectorKind::paper) continue;
    if (spec.kind == DetectorKind::cusum) {
      DetectorSpec step_spec{"", DetectorKind::calibrated, "", "", "", kInfinity, {}};
      spec.cusum.drift_m = calibrate_threshold(validation_scores(step_spec), parse_threshold_rule(options.cusum_drift_rule));
      spec.threshold = kInfinity;
      spec.threshold = calibrate_threshold(validation_scores(spec), parse_threshold_rule(options.cusum_threshold_rule));
      continue;
    }
    const std::string rule = spec.kind == DetectorKind::calibrated ? spec.rule_text : options.motion_threshold_rule;
    spec.threshold = calibrate_threshold(validation_scores(spec), parse_threshold_rule(rule));
  }
}

ScenarioRun scenario_run(ScenarioTrack&& scenario, std::string id, bool external) {
  ScenarioRun run;
  run.id = std::move(id);
  run.name = std::move(scenario.name);
  run.source = std::move(scenario.source);
  run.external = external;
  run.segment = scenario.segment;
  run.track = std::move(scenario.track);
  return run;
}

/// attacks.h5's scenarios (keeping their group names), then every external trace ("trace_<n>").
std::vector<ScenarioRun> read_scenario_runs(const std::filesystem::path& attacks_file, const std::vector<ExternalTrace>& traces,
                                            const CleanDrives& drives) {
  std::vector<ScenarioRun> runs;
  if (!attacks_file.empty()) {
    for (ScenarioTrack& scenario : read_attack_tracks(attacks_file, drives.segments)) {
      std::string id = scenario.id;
      runs.push_back(scenario_run(std::move(scenario), std::move(id), false));
    }
  }
  std::size_t external = 0;
  for (const ExternalTrace& trace : traces) {
    for (ScenarioTrack& scenario : read_external_trace(trace, drives.segments)) {
      runs.push_back(scenario_run(std::move(scenario), fmt::format("trace_{}", external++), true));
    }
  }
  if (runs.empty()) throw ConfigError("", "detect --in attacks.h5 / --trace", "nothing to score: give attacks.h5 or an external trace");
  return runs;
}

/// Runs every detector on every scenario, in parallel; each result lands in its own slot, so any
/// thread count gives the same file.
void score_scenarios(std::vector<ScenarioRun>& runs, const std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                     const DetectOptions& options) {
  const auto run_count = static_cast<long>(runs.size());
#pragma omp parallel for schedule(static, 1)
  for (long k = 0; k < run_count; ++k) {
    ScenarioRun& run = runs[static_cast<std::size_t>(k)];
    const AlignedSegment& segment = drives.segments[run.segment];
    const DetectorInput input = make_detector_input(segment, run.track.lat_deg, run.track.lon_deg, drives.predicted[run.segment]);
    run.gnss_step_m = input.gnss_step_m;
    for (const DetectorSpec& spec : specs) {
      run.outputs.push_back(run_one(spec, input, options, drives.motion, drives.gamma_term_m));
      run.detections.push_back(score_attack(segment.t_boot_s, segment.lat_deg, segment.lon_deg, run.track, run.outputs.back().alarm));
    }
  }
}

/// Seconds per fix of each detector: its total time over all clean drives / their fixes, measured
/// serially so the two threads do not disturb each other.
std::vector<double> detector_seconds_per_fix(const std::vector<DetectorSpec>& specs, const CleanDrives& drives, const DetectOptions& options) {
  std::vector<double> seconds_per_fix;
  for (const DetectorSpec& spec : specs) {
    double seconds = 0.0, fixes = 0.0;
    for (std::size_t s = 0; s < drives.segments.size(); ++s) {
      const auto start = std::chrono::steady_clock::now();
      run_one(spec, drives.inputs[s], options, drives.motion, drives.gamma_term_m);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      fixes += static_cast<double>(drives.segments[s].fix_count());
    }
    seconds_per_fix.push_back(seconds / fixes);
  }
  return seconds_per_fix;
}

CleanTestRun run_on_clean_test(const DetectorSpec& spec, const CleanDrives& drives, const DetectOptions& options) {
  CleanTestRun test;
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    const FixRange& range = drives.ranges[s][kSplitTest];
    if (range.empty()) continue;
    const DetectorOutput out = run_one(spec, drives.inputs[s], options, drives.motion, drives.gamma_term_m);
    const Eigen::Index end = std::min(range.end, drives.segments[s].fix_count());
    test.alarms.emplace_back(out.alarm.begin() + range.begin, out.alarm.begin() + end);
    test.scores.push_back({scores_in(out.score, range), drives.segments[s].t_boot_s[end - 1] - drives.segments[s].t_boot_s[range.begin]});
  }
  return test;
}

void write_detectors(Hdf5Writer& writer, const std::vector<DetectorSpec>& specs, const CleanDrives& drives) {
  std::vector<std::string> ids;
  for (const auto& spec : specs) ids.push_back(spec.id);
  writer.create_group("/detectors");
  writer.set_attribute("/detectors", "names", ids);
  writer.set_attribute("/detectors", "gyro_bias_radps", drives.motion.gyro_bias_radps);
  writer.set_attribute("/detectors", "speed_scale", drives.motion.speed_scale);
  writer.set_attribute("/detectors", "prediction_error_term_m", drives.gamma_term_m);
  for (const DetectorSpec& spec : specs) {
    const std::string group = "/detectors/" + spec.id;
    writer.create_group(group);
    writer.set_attribute(group, "threshold", spec.threshold);
    writer.set_attribute(group, "threshold_rule", spec.rule_text);
    writer.set_attribute(group, "units", spec.units);
    writer.set_attribute(group, "description", spec.description);
    if (spec.kind == DetectorKind::cusum) writer.set_attribute(group, "drift_m", spec.cusum.drift_m);
  }
}

void write_scenario_results(Hdf5Writer& writer, const std::vector<ScenarioRun>& runs, const std::vector<DetectorSpec>& specs,
                            const CleanDrives& drives) {
  Eigen::MatrixXd table(static_cast<Eigen::Index>(runs.size() * specs.size()), 5);
  std::vector<std::string> row_scenario, row_detector;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string group = "/scenarios/" + runs[k].id;
    writer.write(group + "/predicted_step_m", drives.predicted[runs[k].segment], {"m", {}, "LSTM step prediction from fix i to i+1"});
    writer.write(group + "/gnss_step_m", runs[k].gnss_step_m, {"m", {}, "step distance of the (spoofed) fixes"});
    writer.set_attribute(group, "name", runs[k].name);
    writer.set_attribute(group, "source", runs[k].source);
    writer.set_attribute(group, "external", static_cast<std::int64_t>(runs[k].external ? 1 : 0));
    if (runs[k].external) {  // attacks.h5 does not hold these tracks, so detect.h5 keeps them
      writer.set_attribute(group, "segment", static_cast<std::int64_t>(runs[k].segment));
      writer.set_attribute(group, "onset_fix", static_cast<std::int64_t>(runs[k].track.onset_fix));
      writer.write(group + "/spoofed_lat_deg", runs[k].track.lat_deg, {"deg", {}, "the external trace on the segment's fixes"});
      writer.write(group + "/spoofed_lon_deg", runs[k].track.lon_deg, {"deg", {}, ""});
      writer.write(group + "/attacked", runs[k].track.attacked, {"1", {}, "1 on the trace's fixes"});
    }
    for (std::size_t d = 0; d < specs.size(); ++d) {
      writer.write(group + "/" + specs[d].id + "/score", runs[k].outputs[d].score, {specs[d].units, {}, "detector statistic"});
      writer.write(group + "/" + specs[d].id + "/alarm", runs[k].outputs[d].alarm, {"1", {}, "score > threshold"});
      const AttackDetection& detection = runs[k].detections[d];
      const auto row = static_cast<Eigen::Index>(k * specs.size() + d);
      table.row(row) << (detection.detected ? 1.0 : 0.0), detection.time_to_detect_s, detection.offset_at_detection_m,
          detection.max_undetected_offset_m, static_cast<double>(detection.false_alarms_before_onset);
      row_scenario.push_back(runs[k].name);
      row_detector.push_back(specs[d].id);
    }
  }
  writer.write("/results/table", table, {"1,s,m,m,1", {"detected", "time_to_detect_s", "offset_at_detection_m", "max_undetected_offset_m", "false_alarms_before_onset"}, "per (scenario, detector)"});
  writer.write("/results/scenario", row_scenario, {"1", {}, "row labels"});
  writer.write("/results/detector", row_detector, {"1", {}, "row labels"});
}

void write_clean_false_alarms(Hdf5Writer& writer, const DetectorSpec& spec, const CleanTestRun& test) {
  const std::string group = "/clean/" + spec.id;
  writer.create_group(group);
  const double hours = test.hours();
  std::size_t events = 0;
  for (const auto& alarms : test.alarms) events += alarm_event_count(alarms, 0, alarms.size());
  writer.set_attribute(group, "clean_hours", hours);
  writer.set_attribute(group, "alarm_events", static_cast<std::int64_t>(events));
  writer.set_attribute(group, "false_alarms_per_hour", hours > 0.0 ? static_cast<double>(events) / hours : kNaN);
}

void write_roc(Hdf5Writer& writer, const DetectorSpec& spec, std::size_t detector_index, const CleanTestRun& test,
               const std::vector<ScenarioRun>& runs, const DetectOptions& options) {
  std::vector<AttackScores> attack_scores;
  for (const ScenarioRun& run : runs) attack_scores.push_back({run.outputs[detector_index].score, run.track.attacked});
  const RocCurve roc = roc_curve(test.scores, attack_scores, roc_thresholds(test.scores, attack_scores, static_cast<std::size_t>(options.roc_points)));
  const auto points = static_cast<Eigen::Index>(roc.points.size());
  Eigen::VectorXd threshold(points), rate(points), per_hour(points), probability(points);
  for (Eigen::Index p = 0; p < points; ++p) {
    const RocPoint& point = roc.points[static_cast<std::size_t>(p)];
    threshold[p] = point.threshold;
    rate[p] = point.false_alarm_rate;
    per_hour[p] = point.false_alarms_per_hour;
    probability[p] = point.detection_probability;
  }
  const std::string roc_group = "/roc/" + spec.id;
  writer.write(roc_group + "/threshold", threshold, {spec.units, {}, ""});
  writer.write(roc_group + "/false_alarm_rate", rate, {"1", {}, "fraction of clean test fixes above the threshold"});
  writer.write(roc_group + "/false_alarms_per_hour", per_hour, {"1/h", {}, "alarm events per hour of clean driving"});
  writer.write(roc_group + "/detection_probability", probability, {"1", {}, "fraction of scenarios detected"});
  writer.set_attribute(roc_group, "auc", roc.auc);
}

/// Each detector at each common false-alarm budget: its threshold on the clean test fixes (the
/// ROC's operating point; in-sample by design, so the rates are equal), and every scenario scored
/// again at that threshold.
void write_equal_false_alarm(Hdf5Writer& writer, const std::vector<DetectorSpec>& specs, const std::vector<CleanTestRun>& tests,
                             const std::vector<ScenarioRun>& runs, const CleanDrives& drives, const DetectOptions& options) {
  const std::vector<double>& targets = options.equal_false_alarm_per_hour;
  if (targets.empty() || runs.empty() || tests.empty() || tests.front().scores.empty()) return;
  const auto target_count = targets.size();
  Eigen::MatrixXd summary(static_cast<Eigen::Index>(specs.size() * target_count), 7);
  Eigen::MatrixXd table(static_cast<Eigen::Index>(runs.size() * specs.size() * target_count), 7);
  std::vector<std::string> summary_detector, row_scenario, row_detector;
  Eigen::Index row = 0;
  for (std::size_t d = 0; d < specs.size(); ++d) {
    for (std::size_t t = 0; t < target_count; ++t) {
      const FalseAlarmOperatingPoint point = threshold_for_false_alarm_rate(tests[d].scores, targets[t]);
      std::vector<double> times_s;
      for (const ScenarioRun& run : runs) {
        const AlignedSegment& segment = drives.segments[run.segment];
        const AttackDetection detection =
            score_attack(segment.t_boot_s, segment.lat_deg, segment.lon_deg, run.track, alarms_above(run.outputs[d].score, point.threshold));
        if (detection.detected) times_s.push_back(detection.time_to_detect_s);
        table.row(row++) << targets[t], point.threshold, (detection.detected ? 1.0 : 0.0), detection.time_to_detect_s,
            detection.offset_at_detection_m, detection.max_undetected_offset_m, static_cast<double>(detection.false_alarms_before_onset);
        row_scenario.push_back(run.name);
        row_detector.push_back(specs[d].id);
      }
      const double median_s = times_s.empty() ? kNaN : finite_percentile(Eigen::Map<const Eigen::VectorXd>(times_s.data(), static_cast<Eigen::Index>(times_s.size())), 50.0);
      summary.row(static_cast<Eigen::Index>(d * target_count + t)) << targets[t], point.threshold, point.false_alarms_per_hour,
          static_cast<double>(point.alarm_events), static_cast<double>(times_s.size()) / static_cast<double>(runs.size()), median_s,
          static_cast<double>(times_s.size());
      summary_detector.push_back(specs[d].id);
    }
  }
  writer.create_group("/equal_far");
  const double clean_hours = tests.front().hours();
  writer.set_attribute("/equal_far", "clean_hours", clean_hours);
  writer.set_attribute("/equal_far", "resolution_per_hour", 1.0 / clean_hours);
  writer.set_attribute("/equal_far", "threshold_source", std::string("clean test fixes (in-sample: each detector's ROC at the target rate)"));
  writer.write("/equal_far/targets_per_hour", Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(targets.data(), static_cast<Eigen::Index>(target_count))),
               {"1/h", {}, "common false-alarm budgets"});
  writer.write("/equal_far/summary", summary,
               {"1/h,threshold units,1/h,1,1,s,1",
                {"target_per_hour", "threshold", "false_alarms_per_hour", "alarm_events", "detection_rate", "median_time_to_detect_s", "detected_scenarios"},
                "per (detector, target): the operating point and how many scenarios it detects"});
  writer.write("/equal_far/summary_detector", summary_detector, {"1", {}, "row labels of summary"});
  writer.write("/equal_far/table", table,
               {"1/h,threshold units,1,s,m,m,1",
                {"target_per_hour", "threshold", "detected", "time_to_detect_s", "offset_at_detection_m", "max_undetected_offset_m", "false_alarms_before_onset"},
                "per (detector, target, scenario)"});
  writer.write("/equal_far/scenario", row_scenario, {"1", {}, "row labels of table"});
  writer.write("/equal_far/detector", row_detector, {"1", {}, "row labels of table"});
}

void write_latency(Hdf5Writer& writer, const std::vector<DetectorSpec>& specs, const std::vector<double>& seconds_per_fix,
                   const Hdf5Reader& evaluate) {
  writer.create_group("/latency");
  const double lstm_us = evaluate.number_attribute("/", "step_latency_us_median");
  for (std::size_t d = 0; d < specs.size(); ++d) {
    const bool uses_lstm = specs[d].kind == DetectorKind::paper || specs[d].kind == DetectorKind::calibrated || specs[d].kind == DetectorKind::cusum;
    writer.set_attribute("/latency", specs[d].id + "_step_us_median", seconds_per_fix[d] * 1e6 + (uses_lstm ? lstm_us : 0.0));
  }
}

void print_detections(const std::vector<ScenarioRun>& runs, const std::vector<DetectorSpec>& specs) {
  for (const ScenarioRun& run : runs) {
    std::string line = fmt::format("detect: {:<28}", run.name);
    for (std::size_t d = 0; d < specs.size(); ++d) {
      const AttackDetection& detection = run.detections[d];
      line += detection.detected ? fmt::format(" {}:{:.1f}s", specs[d].id, detection.time_to_detect_s) : fmt::format(" {}:miss", specs[d].id);
    }
    std::cout << line << "\n";
  }
}

}  // namespace

DetectOptions DetectOptions::from_manifest(ManifestSection section) {
  DetectOptions options;
  options.detectors = section.strings("detectors", options.detectors, {"paper", "calibrated", "cusum", "displacement", "heading"});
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
  const Hdf5Reader evaluate(inputs.evaluate);
  const CleanDrives drives = read_clean_drives(inputs, evaluate, options, manifest_file);
  std::vector<DetectorSpec> specs = detector_specs(options, drives.gamma_term_m);
  calibrate_on_validation(specs, drives, options);

  std::vector<ScenarioRun> runs = read_scenario_runs(inputs.attacks, options.traces, drives);
  score_scenarios(runs, specs, drives, options);
  const std::vector<double> seconds_per_fix = detector_seconds_per_fix(specs, drives, options);

  Hdf5Writer writer(output);
  write_detectors(writer, specs, drives);
  write_scenario_results(writer, runs, specs, drives);
  // False alarms, ROC and the equal-false-alarm comparison on the clean test fixes.
  std::vector<CleanTestRun> tests;
  for (std::size_t d = 0; d < specs.size(); ++d) {
    tests.push_back(run_on_clean_test(specs[d], drives, options));
    write_clean_false_alarms(writer, specs[d], tests.back());
    if (tests.back().scores.empty() || runs.empty()) continue;
    write_roc(writer, specs[d], d, tests.back(), runs, options);
  }
  write_equal_false_alarm(writer, specs, tests, runs, drives, options);
  write_latency(writer, specs, seconds_per_fix, evaluate);
  write_provenance(writer, provenance);
  writer.commit();
  print_detections(runs, specs);
}

}  // namespace gnssguard
