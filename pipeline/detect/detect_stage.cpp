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
#include "detect/detector.hpp"
#include "detect/metrics.hpp"
#include "detect/motion_detector.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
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
  section.finish();
  return options;
}

void run_detect(const DetectInputs& inputs, const std::filesystem::path& output, const DetectOptions& options,
                const Provenance& provenance, const std::string& manifest_file) {
  const TrainedModel trained = read_model_file(inputs.model);
  const std::vector<AlignedSegment> segments = read_aligned_file(inputs.align);
  const LabelSet labels = read_label_file(inputs.label);
  const auto ranges = split_ranges(labels, segments.size());
  const Hdf5Reader evaluate(inputs.evaluate);
  const std::string term_path = evaluate.has("/threshold_terms/validation") ? "/threshold_terms/validation" : "/threshold_terms/test";
  const Eigen::VectorXd terms = evaluate.read_vector(term_path);
  const std::vector<std::string> term_names = evaluate.strings_attribute(term_path, "names");
  const auto term_index = std::find(term_names.begin(), term_names.end(), options.prediction_error) - term_names.begin();
  if (term_index >= terms.size()) throw DataError(inputs.evaluate.string(), term_path, fmt::format("no threshold term \"{}\"", options.prediction_error));
  const double gamma_term_m = terms[term_index];

  // Clean inputs for every segment (predictions depend on CAN/IMU only, so spoofing does not change them).
  std::vector<Eigen::VectorXd> predicted(segments.size());
  std::vector<DetectorInput> clean(segments.size());
  for (std::size_t s = 0; s < segments.size(); ++s) {
    predicted[s] = predict_segment_steps(trained, segments[s], manifest_file);
    clean[s] = make_detector_input(segments[s], segments[s].lat_deg, segments[s].lon_deg, predicted[s]);
  }

  // Motion model constants from the trusted (training) stretch of the first segment that has one.
  MotionOptions motion;
  motion.window_s = options.window_s;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const FixRange& train = ranges[s][kSplitTrain];
    if (train.empty()) continue;
    const Eigen::Index last = std::min(train.end, segments[s].fix_count()) - 1;
    motion.speed_scale = fit_speed_scale(clean[s], train.begin, last);
    if (clean[s].has_gyro()) motion.gyro_bias_radps = estimate_gyro_bias_radps(clean[s], motion, train.begin, last);
    break;
  }

  // Detectors, with thresholds calibrated on the clean validation fixes.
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
  auto validation_scores = [&](const DetectorSpec& spec) {
    std::vector<Eigen::VectorXd> parts;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      if (ranges[s][kSplitValidation].empty()) continue;
      parts.push_back(scores_in(run_one(spec, clean[s], options, motion, gamma_term_m).score, ranges[s][kSplitValidation]));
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

  // Attack scenarios, in parallel; each result lands in its own slot, so any thread count gives the same file.
  const Hdf5Reader attacks(inputs.attacks);
  const std::vector<std::string> scenario_names = attacks.members("/scenarios");
  struct ScenarioRun {
    std::string name;
    SpoofedTrack track;
    std::size_t segment = 0;
    std::vector<DetectorOutput> outputs;
    std::vector<AttackDetection> detections;
    Eigen::VectorXd gnss_step_m;
  };
  std::vector<ScenarioRun> runs(scenario_names.size());
  for (std::size_t k = 0; k < scenario_names.size(); ++k) {
    const std::string group = "/scenarios/" + scenario_names[k];
    ScenarioRun& run = runs[k];
    run.name = attacks.string_attribute(group, "name");
    run.segment = static_cast<std::size_t>(attacks.integer_attribute(group, "segment"));
    if (run.segment >= segments.size()) throw DataError(inputs.attacks.string(), group, fmt::format("segment {} not in align.h5", run.segment));
    const Eigen::Index fixes = segments[run.segment].fix_count();
    run.track.lat_deg = attacks.read_vector(group + "/spoofed_lat_deg", fixes);
    run.track.lon_deg = attacks.read_vector(group + "/spoofed_lon_deg", fixes);
    run.track.speed_mps = attacks.read_vector(group + "/spoofed_speed_mps", fixes);
    run.track.attacked = attacks.read_uint8(group + "/attacked", fixes);
    run.track.onset_fix = attacks.integer_attribute(group, "onset_fix");
  }
  std::vector<double> detector_seconds(specs.size(), 0.0);
  std::vector<double> detector_fixes(specs.size(), 0.0);
  const auto run_count = static_cast<long>(runs.size());
#pragma omp parallel for schedule(static, 1)
  for (long k = 0; k < run_count; ++k) {
    ScenarioRun& run = runs[static_cast<std::size_t>(k)];
    const AlignedSegment& segment = segments[run.segment];
    const DetectorInput input = make_detector_input(segment, run.track.lat_deg, run.track.lon_deg, predicted[run.segment]);
    run.gnss_step_m = input.gnss_step_m;
    for (const DetectorSpec& spec : specs) {
      run.outputs.push_back(run_one(spec, input, options, motion, gamma_term_m));
      run.detections.push_back(score_attack(segment.t_boot_s, segment.lat_deg, segment.lon_deg, run.track, run.outputs.back().alarm));
    }
  }
  // Latency, measured serially on the clean drives so the two threads do not disturb each other.
  for (std::size_t d = 0; d < specs.size(); ++d) {
    for (std::size_t s = 0; s < segments.size(); ++s) {
      const auto start = std::chrono::steady_clock::now();
      run_one(specs[d], clean[s], options, motion, gamma_term_m);
      detector_seconds[d] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      detector_fixes[d] += static_cast<double>(segments[s].fix_count());
    }
  }

  Hdf5Writer writer(output);
  std::vector<std::string> ids;
  for (const auto& spec : specs) ids.push_back(spec.id);
  writer.create_group("/detectors");
  writer.set_attribute("/detectors", "names", ids);
  writer.set_attribute("/detectors", "gyro_bias_radps", motion.gyro_bias_radps);
  writer.set_attribute("/detectors", "speed_scale", motion.speed_scale);
  writer.set_attribute("/detectors", "prediction_error_term_m", gamma_term_m);
  for (std::size_t d = 0; d < specs.size(); ++d) {
    const std::string group = "/detectors/" + specs[d].id;
    writer.create_group(group);
    writer.set_attribute(group, "threshold", specs[d].threshold);
    writer.set_attribute(group, "threshold_rule", specs[d].rule_text);
    writer.set_attribute(group, "units", specs[d].units);
    writer.set_attribute(group, "description", specs[d].description);
    if (specs[d].kind == DetectorKind::cusum) writer.set_attribute(group, "drift_m", specs[d].cusum.drift_m);
  }

  Eigen::MatrixXd table(static_cast<Eigen::Index>(runs.size() * specs.size()), 5);
  std::vector<std::string> row_scenario, row_detector;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string group = "/scenarios/" + scenario_names[k];
    writer.write(group + "/predicted_step_m", predicted[runs[k].segment], {"m", {}, "LSTM step prediction from fix i to i+1"});
    writer.write(group + "/gnss_step_m", runs[k].gnss_step_m, {"m", {}, "step distance of the (spoofed) fixes"});
    writer.set_attribute(group, "name", runs[k].name);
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

  // False alarms and ROC on the clean test fixes.
  for (std::size_t d = 0; d < specs.size(); ++d) {
    std::vector<std::vector<std::uint8_t>> clean_alarms;
    std::vector<double> durations_s;
    std::vector<CleanScores> clean_scores;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      const FixRange& range = ranges[s][kSplitTest];
      if (range.empty()) continue;
      const DetectorOutput out = run_one(specs[d], clean[s], options, motion, gamma_term_m);
      const Eigen::Index end = std::min(range.end, segments[s].fix_count());
      clean_alarms.emplace_back(out.alarm.begin() + range.begin, out.alarm.begin() + end);
      durations_s.push_back(segments[s].t_boot_s[end - 1] - segments[s].t_boot_s[range.begin]);
      clean_scores.push_back({scores_in(out.score, range), durations_s.back()});
    }
    const std::string group = "/clean/" + specs[d].id;
    writer.create_group(group);
    double hours = 0.0;
    for (double duration : durations_s) hours += duration / 3600.0;
    std::size_t events = 0;
    for (const auto& alarms : clean_alarms) events += alarm_event_count(alarms, 0, alarms.size());
    writer.set_attribute(group, "clean_hours", hours);
    writer.set_attribute(group, "alarm_events", static_cast<std::int64_t>(events));
    writer.set_attribute(group, "false_alarms_per_hour", hours > 0.0 ? static_cast<double>(events) / hours : kNaN);
    if (clean_scores.empty() || runs.empty()) continue;
    std::vector<AttackScores> attack_scores;
    for (const ScenarioRun& run : runs) attack_scores.push_back({run.outputs[d].score, run.track.attacked});
    const RocCurve roc = roc_curve(clean_scores, attack_scores, roc_thresholds(clean_scores, attack_scores, static_cast<std::size_t>(options.roc_points)));
    const auto points = static_cast<Eigen::Index>(roc.points.size());
    Eigen::VectorXd threshold(points), rate(points), per_hour(points), probability(points);
    for (Eigen::Index p = 0; p < points; ++p) {
      const RocPoint& point = roc.points[static_cast<std::size_t>(p)];
      threshold[p] = point.threshold;
      rate[p] = point.false_alarm_rate;
      per_hour[p] = point.false_alarms_per_hour;
      probability[p] = point.detection_probability;
    }
    const std::string roc_group = "/roc/" + specs[d].id;
    writer.write(roc_group + "/threshold", threshold, {specs[d].units, {}, ""});
    writer.write(roc_group + "/false_alarm_rate", rate, {"1", {}, "fraction of clean test fixes above the threshold"});
    writer.write(roc_group + "/false_alarms_per_hour", per_hour, {"1/h", {}, "alarm events per hour of clean driving"});
    writer.write(roc_group + "/detection_probability", probability, {"1", {}, "fraction of scenarios detected"});
    writer.set_attribute(roc_group, "auc", roc.auc);
  }
  writer.create_group("/latency");
  const double lstm_us = evaluate.number_attribute("/", "step_latency_us_median");
  for (std::size_t d = 0; d < specs.size(); ++d) {
    const bool uses_lstm = specs[d].kind == DetectorKind::paper || specs[d].kind == DetectorKind::calibrated || specs[d].kind == DetectorKind::cusum;
    writer.set_attribute("/latency", specs[d].id + "_step_us_median", detector_seconds[d] / detector_fixes[d] * 1e6 + (uses_lstm ? lstm_us : 0.0));
  }
  write_provenance(writer, provenance);
  writer.commit();

  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::string line = fmt::format("detect: {:<28}", runs[k].name);
    for (std::size_t d = 0; d < specs.size(); ++d) {
      const AttackDetection& detection = runs[k].detections[d];
      line += detection.detected ? fmt::format(" {}:{:.1f}s", specs[d].id, detection.time_to_detect_s) : fmt::format(" {}:miss", specs[d].id);
    }
    std::cout << line << "\n";
  }
}

}  // namespace gnssguard
