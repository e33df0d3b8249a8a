// Predictions on the clean drives, calibration on their validation fixes, runs on their test fixes.
#include "detection/evaluation/clean_drives.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/concatenate.hpp"
#include "core/parallel_for.hpp"
#include "detection/detectors/monitor/monitor_fit.hpp"
#include "detection/noise/noise_fit.hpp"
#include "detection/registry/detect_options.hpp"
#include "detection/signals/drive_concatenation.hpp"
#include "detection/thresholds/car_tail.hpp"
#include "detection/thresholds/designed_threshold.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"
#include "model/lstm_predictor.hpp"
#include "predictor/predictor_data.hpp"

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// 60 s at 10 Hz: about 60 independent samples of a phone's wobble (correlated over 0.5 to 2 s).
constexpr int kRouteNoiseSelectionFixes = 600;

Eigen::VectorXd predict_segment_steps(const TrainedModel& trained, const AlignedSegment& segment,
                                      const std::string& manifest_file) {
  const Eigen::MatrixXf scaled =
      normalize_features(feature_matrix(segment, trained.feature_names, manifest_file),
                         trained.normalization_min, trained.normalization_max);
  const int window = trained.model.config.window;
  const auto features = static_cast<Eigen::Index>(scaled.cols());
  Eigen::VectorXd predicted = Eigen::VectorXd::Constant(segment.fix_count(), kNaN);
  const Eigen::Index samples = segment.fix_count() - window + 1;
  if (samples <= 0) return predicted;
  Eigen::MatrixXf inputs(samples, window * features);
  for (Eigen::Index k = 0; k < samples; ++k) {
    for (int step = 0; step < window; ++step)
      inputs.row(k).segment(step * features, features) = scaled.row(k + step);
  }
  const Eigen::VectorXf output = predict(trained.model, inputs);
  for (Eigen::Index k = 0; k < samples; ++k) predicted[k + window - 1] = static_cast<double>(output[k]);
  return predicted;
}

Eigen::VectorXd scores_in(const Eigen::VectorXd& score, const FixRange& range) {
  const Eigen::Index end = std::min(range.end, score.size());
  return range.empty() || end <= range.begin ? Eigen::VectorXd()
                                             : Eigen::VectorXd(score.segment(range.begin, end - range.begin));
}

std::vector<DetectorInput> training_stretches(const CleanDrives& drives) {
  std::vector<DetectorInput> training;
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    const FixRange& train = drives.ranges[s][kSplitTrain];
    if (!train.empty()) training.push_back(fix_stretch(drives.inputs[s], train.begin, train.end - 1));
  }
  return training;
}

/// The monitor is fitted on the training fixes; its thresholds follow from the designed rate, or
/// (none given) from a nominal 1 per hour with the score's threshold set by the rule on validation.
void fit_monitor_spec(DetectorSpec& spec, const CleanDrives& drives, const DetectOptions& options) {
  const std::vector<DetectorInput> training = training_stretches(drives);
  MonitorOptions base;
  base.cusum_drift_k = options.monitor.monitor_cusum_drift_k;
  spec.monitor = fit_monitor(training, drives.motion, base).options;
  if (options.monitor.monitor_continuity == MonitorContinuity::route) {
    // Prototype for the integrator (DriveMonitor's choice belongs to the filter): through a route
    // the heading-noise choice made once decides hours, not a minute, so it is made on 60 s of
    // moving updates instead of 15 s; the noisiest candidate scores meanwhile, once per route.
    spec.monitor.noise_selection_fixes = kRouteNoiseSelectionFixes;
  }
  spec.monitor.thresholds = monitor_thresholds_for_rate(
      spec.monitor, options.thresholds.false_alarms_per_hour.value_or(1.0), fix_rate_hz(training));
  spec.threshold = 1.0;
}

/// Motion model constants from the trusted (training) stretch of the first segment that has one.
MotionOptions fit_motion_model(const CleanDrives& drives, const DetectOptions& options) {
  MotionOptions motion;
  motion.window_s = options.residuals.window_s;
  motion.heading_source = options.residuals.heading_source;
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    const FixRange& train = drives.ranges[s][kSplitTrain];
    if (train.empty()) continue;
    const Eigen::Index last = std::min(train.end, drives.segments[s].fix_count()) - 1;
    motion.speed_scale = fit_speed_scale(drives.inputs[s], train.begin, last);
    if (drives.inputs[s].has_gyro())
      motion.gyro_bias_radps = estimate_gyro_bias_radps(drives.inputs[s], motion, train.begin, last);
    break;
  }
  const std::vector<DetectorInput> training = training_stretches(drives);  // the noise model pools them
  if (!training.empty()) motion.noise = fit_noise_model(training, motion).model;
  return motion;
}

}  // namespace

std::vector<std::vector<FixRange>> split_ranges(const LabelSet& labels, std::size_t segment_count) {
  std::vector<std::vector<FixRange>> ranges(segment_count, std::vector<FixRange>(3));
  for (Eigen::Index i = 0; i < labels.size(); ++i) {
    const auto segment = static_cast<std::size_t>(labels.segment[static_cast<std::size_t>(i)]);
    const auto split = static_cast<std::size_t>(labels.split[static_cast<std::size_t>(i)]);
    if (segment >= segment_count || split > 2) continue;
    FixRange& range = ranges[segment][split];
    // Label fix f is the step f -> f+1, whose residual is stored at f+1: the split's residuals are
    // at first+1 .. last+1. The one at its first fix is the previous split's last step.
    const Eigen::Index fix = labels.fix_index[static_cast<std::size_t>(i)];
    if (range.begin < 0) range.begin = fix + 1;
    range.end = fix + 2;
  }
  return ranges;
}

double CleanTestRun::hours() const {
  double total = 0.0;
  for (const CleanScores& stretch : scores) total += stretch.duration_s / 3600.0;
  return total;
}

CleanDrives make_clean_drives(const TrainedModel& trained, std::vector<AlignedSegment> segments,
                              const LabelSet& labels, double gamma_term_m, const DetectOptions& options,
                              const std::string& manifest_file) {
  CleanDrives drives;
  drives.segments = std::move(segments);
  drives.ranges = split_ranges(labels, drives.segments.size());
  drives.gamma_term_m = gamma_term_m;
  // Predictions depend on CAN/IMU only, so spoofing does not change them: one per segment serves all.
  drives.predicted.resize(drives.segments.size());
  drives.inputs.resize(drives.segments.size());
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    drives.predicted[s] = predict_segment_steps(trained, drives.segments[s], manifest_file);
    drives.inputs[s] = make_detector_input(drives.segments[s], drives.segments[s].lat_deg,
                                           drives.segments[s].lon_deg, drives.predicted[s]);
  }
  drives.motion = fit_motion_model(drives, options);
  if (options.monitor.monitor_continuity == MonitorContinuity::route) {
    for (std::size_t split = 0; split < 3; ++split)
      drives.monitor_runs.push_back(route_runs(drives.segments, drives.ranges, split));
  }
  drives.route_calibration_of.assign(drives.segments.size(), -1);
  if (options.learning.noise_learning == NoiseLearning::drive) {
    // Segments are sorted by route, then number: a segment after others of its own route learns on
    // the latest drive_learning_segments of them (as they were recorded), which follows a phone
    // gyro's wobble and bias as they drift over a drive better than the drive's first stretch.
    std::vector<std::size_t> learns_before;
    for (std::size_t s = 1; s < drives.segments.size(); ++s) {
      if (route_of(drives.segments[s].source) != route_of(drives.segments[s - 1].source)) continue;
      drives.route_calibration_of[s] = static_cast<int>(learns_before.size());
      learns_before.push_back(s);
    }
    drives.route_calibrations.resize(learns_before.size());
    parallel_for(learns_before.size(), [&](std::size_t k) {
      const std::size_t s = learns_before[k];
      const std::string route = route_of(drives.segments[s].source);
      std::size_t first = s - 1;
      while (first > 0 && s - first < static_cast<std::size_t>(options.learning.drive_learning_segments) &&
             route_of(drives.segments[first - 1].source) == route) {
        --first;
      }
      const std::vector<DetectorInput> earlier(drives.inputs.begin() + static_cast<std::ptrdiff_t>(first),
                                               drives.inputs.begin() + static_cast<std::ptrdiff_t>(s));
      drives.route_calibrations[k] =
          calibrate_on_segments(earlier, drives.motion, drive_learning_options(options));
    });
  }
  return drives;
}

const DriveCalibration* CleanDrives::learnt_before(std::size_t s) const {
  const int k = s < route_calibration_of.size() ? route_calibration_of[s] : -1;
  return k < 0 ? nullptr : &route_calibrations[static_cast<std::size_t>(k)];
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The time the steps of `range` cover: from the fix before its first residual to its last.
double range_seconds(const AlignedSegment& segment, const FixRange& range) {
  const Eigen::Index end = std::min(range.end, segment.fix_count());
  return end <= range.begin
             ? 0.0
             : segment.t_boot_s[end - 1] - segment.t_boot_s[std::max<Eigen::Index>(range.begin - 1, 0)];
}

/// The part of `range` a detector scored: none of the drive's learning stretch before `first_scored_fix`.
FixRange scored_part(const FixRange& range, Eigen::Index first_scored_fix) {
  return {std::max(range.begin, first_scored_fix), range.end};
}

}  // namespace

double scored_seconds(const AlignedSegment& segment, const FixRange& range, Eigen::Index first_scored_fix) {
  return range_seconds(segment, scored_part(range, first_scored_fix));
}

namespace {

/// `visit(segment, range, output)` for every segment with fixes in `split`: the detector run on the
/// whole segment with what its drive learnt before it.
template <typename Visit>
void for_each_run_on_split(const DetectorSpec& spec, const CleanDrives& drives, const DetectOptions& options,
                           std::size_t split, Visit visit) {
  if (runs_through_routes(spec, options)) {
    for (const std::vector<std::size_t>& run : drives.monitor_runs[split].runs) {
      const std::vector<DetectorOutput> outputs = run_through_route(spec, drives, run, options);
      for (std::size_t k = 0; k < run.size(); ++k) visit(run[k], drives.ranges[run[k]][split], outputs[k]);
    }
    return;
  }
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    const FixRange& range = drives.ranges[s][split];
    if (range.empty()) continue;
    visit(s, range, run_on_segment(spec, drives, s, drives.inputs[s], options));
  }
}

/// A detector's scores on the clean validation fixes, one vector per segment, and the hours it scored.
struct ValidationScores {
  std::vector<Eigen::VectorXd> parts;
  double hours = 0.0;
};
ValidationScores validation_scores(const DetectorSpec& spec, const CleanDrives& drives,
                                   const DetectOptions& options) {
  ValidationScores scores;
  for_each_run_on_split(spec, drives, options, kSplitValidation,
                        [&](std::size_t s, const FixRange& range, const DetectorOutput& out) {
                          scores.parts.push_back(scores_in(out.score, range));
                          scores.hours +=
                              scored_seconds(drives.segments[s], range, out.first_scored_fix) / 3600.0;
                        });
  return scores;
}

}  // namespace

DesignInputs validation_design_inputs(const CleanDrives& drives, const DetectOptions& options) {
  DesignInputs design;
  design.false_alarms_per_hour = *options.thresholds.false_alarms_per_hour;
  design.tail_base_percentile = options.thresholds.tail_base_percentile;
  std::vector<double> dt_s;
  for (std::size_t s = 0; s < drives.segments.size(); ++s) {
    const FixRange& range = drives.ranges[s][kSplitValidation];
    if (range.empty()) continue;
    design.validation_hours += range_seconds(drives.segments[s], range) / 3600.0;
    const Eigen::Index end = std::min(range.end, drives.segments[s].fix_count());
    for (Eigen::Index i = range.begin; i < end; ++i) dt_s.push_back(drives.segments[s].dt_s[i - 1]);
  }
  const double median_dt_s =
      dt_s.empty()
          ? NAN
          : finite_percentile(
                Eigen::Map<const Eigen::VectorXd>(dt_s.data(), static_cast<Eigen::Index>(dt_s.size())), 50.0);
  if (std::isfinite(median_dt_s) && median_dt_s > 0.0) design.fixes_per_hour = 3600.0 / median_dt_s;
  return design;
}

namespace {

/// The threshold for the designed rate, and the rule text that says how it was designed.
void design_on_validation(DetectorSpec& spec, const CleanDrives& drives, const DetectOptions& options,
                          DesignInputs design) {
  if (spec.design.null_model == NullModel::empirical_tail) {
    ValidationScores validation = validation_scores(spec, drives, options);
    design.validation_scores = std::move(validation.parts);
    design.validation_hours = validation.hours;  // a detector learning per drive scores less than all of it
    const TailFit fit = fit_score_tail(design, spec.id);
    spec.threshold = design_threshold(spec.design, design, spec.id);
    spec.rule_text = fmt::format(
        "designed {}/h: GPD (PWM) over {} runs above p{} = {:.4g} in {:.3g} validation h, xi {:.3f} (fitted "
        "{:.3f}), sigma {:.4g}",
        design.false_alarms_per_hour, fit.cluster_count, design.tail_base_percentile, fit.base_level,
        design.validation_hours, fit.shape, fit.fitted_shape, fit.scale);
  } else {
    spec.threshold = design_threshold(spec.design, design, spec.id);
    spec.rule_text =
        fmt::format("designed {}/h: {} at {:.0f} fixes/h", design.false_alarms_per_hour,
                    spec.design.null_model == NullModel::chi_square
                        ? fmt::format("chi-square({})", spec.design.degrees_of_freedom)
                    : spec.design.null_model == NullModel::chi
                        ? fmt::format("chi({}) after the drive's null check", spec.design.degrees_of_freedom)
                        : fmt::format("CUSUM ARL, k {}", spec.design.cusum_drift),
                    design.fixes_per_hour);
  }
  spec.design.designed_false_alarms_per_hour = design.false_alarms_per_hour;
}

}  // namespace

void calibrate_on_validation(std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                             const DetectOptions& options) {
  for (DetectorSpec& spec : specs) {
    if (spec.row->threshold_setting == ThresholdSetting::published)
      continue;  // the paper's gamma, as published
    if (spec.row->threshold_setting == ThresholdSetting::closed_form_fit) {
      // Its two statistics have closed-form nulls (the clipped window's saddlepoint tail, the
      // clipped CUSUM's Markov-chain run length): the fit sets both thresholds for the rate and
      // scores their ratio, so the alarm threshold is 1.
      fit_monitor_spec(spec, drives, options);
      if (options.thresholds.false_alarms_per_hour) {
        spec.design.designed_false_alarms_per_hour = *options.thresholds.false_alarms_per_hour;
      } else {
        spec.threshold = calibrate_threshold(concatenate(validation_scores(spec, drives, options).parts),
                                             *spec.threshold_rule);
      }
      continue;
    }
    if (spec.drift_rule) {
      // k: the part of |residual| clean steps produce anyway, from its rule in both modes.
      spec.cusum.drift_m = calibrate_threshold(
          concatenate(validation_scores(step_residual_spec(), drives, options).parts), *spec.drift_rule);
      spec.threshold = kInfinity;
    }
    if (options.thresholds.false_alarms_per_hour) {
      design_on_validation(spec, drives, options, validation_design_inputs(drives, options));
      continue;
    }
    if (!spec.threshold_rule) continue;  // a detector without a rule keeps the threshold it was built with
    spec.threshold = calibrate_threshold(concatenate(validation_scores(spec, drives, options).parts),
                                         *spec.threshold_rule);
  }
}

namespace {

/// `output` with its scores divided by segment `segment`'s score scale (the car tail's).
DetectorOutput scaled_for_segment(const DetectorSpec& spec, std::size_t segment, DetectorOutput output) {
  if (segment < spec.score_scale_of_segment.size() && spec.score_scale_of_segment[segment] != 1.0) {
    output.score /= spec.score_scale_of_segment[segment];
    output.alarm = alarms_above(output.score, spec.threshold);
  }
  return output;
}

/// Fixes [at, at + count) of `all`, a run over several segments, as one segment's output.
DetectorOutput cut_out(const DetectorOutput& all, Eigen::Index at, Eigen::Index count) {
  DetectorOutput part;
  part.residual = all.residual.segment(at, count);
  part.score = all.score.segment(at, count);
  part.alarm.assign(all.alarm.begin() + at, all.alarm.begin() + at + count);
  part.threshold = all.threshold;
  part.first_scored_fix = std::clamp<Eigen::Index>(all.first_scored_fix - at, 0, count);
  return part;
}

/// The detector through `parts` as one drive, cut back into one output per part.
std::vector<DetectorOutput> run_through(const DetectorSpec& spec, const CleanDrives& drives,
                                        const std::vector<std::size_t>& segments,
                                        const std::vector<DetectorInput>& parts,
                                        const DetectOptions& options) {
  // Each boundary's step on the GNSS clock, as dt_s within a segment: the boot clock's difference
  // carries the fixes' logging jitter (about 10 ms, 0.15 m along the track at 15 m/s, several
  // sigmas of the monitor's along-track innovation), which alarmed at most boundaries.
  std::vector<double> boundary_dt_s;
  for (std::size_t k = 1; k < segments.size(); ++k) {
    const AlignedSegment& before = drives.segments[segments[k - 1]];
    boundary_dt_s.push_back(drives.segments[segments[k]].t_utc_s[0] - before.t_utc_s[before.fix_count() - 1]);
  }
  const DetectorInput all = concatenate_drive(parts, boundary_dt_s, drives.segments[segments.front()].source);
  // No learnt_before: a detector that runs through routes learns from the route itself.
  const DetectorOutput output = run_detector(spec, all, options, drives.motion, drives.gamma_term_m);
  std::vector<DetectorOutput> outputs;
  Eigen::Index at = 0;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    outputs.push_back(scaled_for_segment(spec, segments[k], cut_out(output, at, parts[k].fix_count())));
    at += parts[k].fix_count();
  }
  return outputs;
}

}  // namespace

DetectorOutput run_on_segment(const DetectorSpec& spec, const CleanDrives& drives, std::size_t segment,
                              const DetectorInput& input, const DetectOptions& options) {
  return scaled_for_segment(
      spec, segment,
      run_detector(spec, input, options, drives.motion, drives.gamma_term_m, drives.learnt_before(segment)));
}

bool runs_through_routes(const DetectorSpec& spec, const DetectOptions& options) {
  return options.monitor.monitor_continuity == MonitorContinuity::route && spec.row->name == "monitor";
}

std::vector<DetectorOutput> run_through_route(const DetectorSpec& spec, const CleanDrives& drives,
                                              const std::vector<std::size_t>& run,
                                              const DetectOptions& options) {
  std::vector<DetectorInput> parts;
  for (const std::size_t s : run) parts.push_back(drives.inputs[s]);
  return run_through(spec, drives, run, parts, options);
}

DetectorOutput run_on_attacked_segment(const DetectorSpec& spec, const CleanDrives& drives,
                                       std::size_t segment, const DetectorInput& input,
                                       const DetectOptions& options) {
  const int r = runs_through_routes(spec, options) ? drives.monitor_runs[kSplitTest].run_of(segment) : -1;
  if (r < 0) return run_on_segment(spec, drives, segment, input, options);
  const std::vector<std::size_t>& run = drives.monitor_runs[kSplitTest].runs[static_cast<std::size_t>(r)];
  std::vector<std::size_t> warmed;
  std::vector<DetectorInput> parts;
  for (std::size_t k = 0; run[k] != segment; ++k) {
    warmed.push_back(run[k]);
    parts.push_back(drives.inputs[run[k]]);
  }
  warmed.push_back(segment);
  parts.push_back(input);
  return std::move(run_through(spec, drives, warmed, parts, options).back());
}

CleanTestRun run_on_clean_test(const DetectorSpec& spec, const CleanDrives& drives,
                               const DetectOptions& options) {
  CleanTestRun test;
  for_each_run_on_split(
      spec, drives, options, kSplitTest,
      [&](std::size_t s, const FixRange& range, const DetectorOutput& out) {
        const Eigen::Index end = std::min(range.end, drives.segments[s].fix_count());
        test.alarms.emplace_back(out.alarm.begin() + range.begin, out.alarm.begin() + end);
        test.scores.push_back(
            {scores_in(out.score, range), scored_seconds(drives.segments[s], range, out.first_scored_fix)});
        test.speeds_mps.push_back(scores_in(drives.segments[s].can_speed_mps, range));
      });
  return test;
}

std::vector<double> detector_seconds_per_fix(const std::vector<DetectorSpec>& specs,
                                             const CleanDrives& drives, const DetectOptions& options) {
  std::vector<double> seconds_per_fix;
  for (const DetectorSpec& spec : specs) {
    double seconds = 0.0, fixes = 0.0;
    for (std::size_t s = 0; s < drives.segments.size(); ++s) {
      const auto start = std::chrono::steady_clock::now();
      run_on_segment(spec, drives, s, drives.inputs[s], options);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      fixes += static_cast<double>(drives.segments[s].fix_count());
    }
    seconds_per_fix.push_back(seconds / fixes);
  }
  return seconds_per_fix;
}

}  // namespace gnssguard
