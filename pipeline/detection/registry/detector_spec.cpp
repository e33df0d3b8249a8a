// Building the detector list from [detect] and dispatching to each detector.
#include "detection/registry/detector_spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "detection/settings/detect_options.hpp"
#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/noise/drive_calibration.hpp"

namespace gnssguard {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A threshold rule as part of a detector id: "percentile:99" -> "p99", "max*1.2" -> "maxx1_2".
std::string rule_id(const std::string& rule) {
  std::string id = rule;
  for (const auto& [from, to] : {std::pair{"percentile:", "p"}, std::pair{"*", "x"}, std::pair{".", "_"}}) {
    for (std::size_t at = id.find(from); at != std::string::npos; at = id.find(from)) id.replace(at, std::string(from).size(), to);
  }
  return id;
}

}  // namespace

std::vector<DetectorSpec> detector_specs(const DetectOptions& options, double gamma_term_m) {
  std::vector<DetectorSpec> specs;
  for (const std::string& name : options.detectors) {
    if (name == "paper") {
      specs.push_back({"paper", DetectorKind::paper, fmt::format("gnss_error_m {} + validation {}", options.gnss_error_m, options.prediction_error), "m",
                       "|GNSS step - predicted step| > gamma (Dasgupta et al. 2021)", options.gnss_error_m + gamma_term_m, {}, {}, {}, {}});
    } else if (name == "calibrated" && options.false_alarms_per_hour) {  // one designed threshold, not one per rule
      specs.push_back({"calibrated", DetectorKind::calibrated, "designed", "sigma",
                       "paper residual / its noise-model sigma, threshold designed for a false-alarm rate", kInfinity, {}, {}, {}, {}});
    } else if (name == "calibrated") {
      for (const auto& rule : options.calibrated_rules) {
        specs.push_back({"calibrated_" + rule_id(rule), DetectorKind::calibrated, rule, "sigma",
                         "paper residual / its noise-model sigma, threshold from clean validation scores", kInfinity, {}, {}, {}, {}});
      }
    } else if (name == "cusum") {
      specs.push_back({"cusum", DetectorKind::cusum, options.cusum_drift_rule + " / " + options.cusum_threshold_rule, "sigma",
                       "one-sided CUSUM of |step residual| / sigma - k (Page 1954)", kInfinity, {}, {}, {}, {}});
    } else if (name == "displacement") {
      specs.push_back({"displacement", DetectorKind::displacement, options.motion_threshold_rule, "sigma",
                       "GNSS displacement vector vs dead reckoning (CAN speed, gyro yaw) over window_s, Mahalanobis length", kInfinity, {}, {}, {}, {}});
    } else if (name == "monitor") {
      const std::string rule = options.false_alarms_per_hour ? fmt::format("designed {} per hour: chi-square window NIS and Siegmund CUSUMs", *options.false_alarms_per_hour)
                                                             : options.motion_threshold_rule;
      specs.push_back({"monitor", DetectorKind::monitor, rule, "ratio",
                       "EKF consistency monitor (CAN speed, gyro; Tanil et al. 2018): max(windowed NIS, CUSUM) / its designed threshold",
                       kInfinity, {}, {}, {}, {}});
    } else if (name == "heading") {
      specs.push_back({"heading", DetectorKind::heading, options.motion_threshold_rule, "sigma",
                       "GNSS course change vs integrated gyro yaw over window_s, / its noise-model sigma", kInfinity, {}, {}, {}, {}});
    }
  }
  if (options.noise_learning == "drive" && options.false_alarms_per_hour) {
    // Learnt per drive and scaled until their null holds there, these scores have closed-form
    // nulls; a tail fitted to another car's validation would carry that car's tail instead.
    for (DetectorSpec& spec : specs) {
      if (spec.kind == DetectorKind::calibrated || spec.kind == DetectorKind::heading) spec.design = {NullModel::chi, 1.0};
      if (spec.kind == DetectorKind::displacement) spec.design = {NullModel::chi, 2.0};
    }
  }
  return specs;
}

namespace {

// The detector with the motion constants and the model's prediction scale it scores under.
DetectorOutput run_with(const DetectorSpec& spec, const DetectorInput& input, const DetectOptions& options,
                        const MotionOptions& motion, double prediction_scale, double gamma_term_m) {
  StepResidualOptions steps;
  steps.gap_policy = parse_gap_policy(options.gap_policy, "detect.gap_policy");
  steps.noise = motion.noise;  // calibrated and CUSUM score in sigmas; the paper detector drops it
  steps.prediction_scale = prediction_scale;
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
    case DetectorKind::monitor: return run_monitor_detector(input, spec.monitor, motion, spec.threshold);
  }
  return {};
}

// The drive's motion constants with the sigmas of `kind` scaled for its null check.
MotionOptions for_detector(const DriveCalibration& drive, DetectorKind kind) {
  MotionOptions motion = drive.motion;
  const double factor = kind == DetectorKind::displacement ? drive.sigma_scale.displacement
                        : kind == DetectorKind::heading    ? drive.sigma_scale.heading
                                                           : drive.sigma_scale.step;
  motion.noise = scaled_noise(motion.noise, factor);
  return motion;
}

}  // namespace

bool learns_noise_per_drive(const DetectorSpec& spec, const DetectOptions& options) {
  // The paper's detector is the reproduction (metres and gamma); the monitor learns per drive itself.
  const bool scores_in_sigmas = spec.kind == DetectorKind::calibrated || spec.kind == DetectorKind::cusum ||
                                spec.kind == DetectorKind::displacement || spec.kind == DetectorKind::heading;
  return scores_in_sigmas && options.noise_learning == "drive";
}

DriveLearningOptions drive_learning_options(const DetectOptions& options) {
  DriveLearningOptions learning;
  learning.learning_moving_s = options.drive_learning_moving_s;
  learning.steps.gap_policy = parse_gap_policy(options.gap_policy, "detect.gap_policy");
  return learning;
}

DetectorOutput run_detector(const DetectorSpec& spec, const DetectorInput& input, const DetectOptions& options,
                            const MotionOptions& motion, double gamma_term_m, const DriveCalibration* learnt_before) {
  if (!learns_noise_per_drive(spec, options)) return run_with(spec, input, options, motion, 1.0, gamma_term_m);
  if (learnt_before) {
    return run_with(spec, with_can_latency_removed(input, learnt_before->can_latency_s), options, for_detector(*learnt_before, spec.kind),
                    learnt_before->prediction_scale, gamma_term_m);
  }
  const DriveCalibration drive = calibrate_on_drive(input, motion, drive_learning_options(options));
  DetectorOutput output = run_with(spec, drive.input, options, for_detector(drive, spec.kind), drive.prediction_scale, gamma_term_m);
  output.first_scored_fix = drive.first_scored_fix;
  for (Eigen::Index i = 0; i < std::min(drive.first_scored_fix, output.score.size()); ++i) {
    output.score[i] = NAN;
    output.alarm[static_cast<std::size_t>(i)] = 0;
  }
  return output;
}

}  // namespace gnssguard
