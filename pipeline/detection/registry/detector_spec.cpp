// Building the detector list from [detect] and running each detector through its row.
#include "detection/registry/detector_spec.hpp"

#include <algorithm>
#include <cmath>

#include "detection/registry/detect_options.hpp"

namespace gnssguard {

std::vector<DetectorSpec> detector_specs(const DetectOptions& options, double gamma_term_m) {
  std::vector<DetectorSpec> specs;
  for (const std::string& name : options.detectors) {
    const DetectorRow& row = detector_row(name);
    for (DetectorSpec& spec : row.specs(row, options, gamma_term_m)) specs.push_back(std::move(spec));
  }
  if (options.learning.noise_learning == NoiseLearning::drive && options.thresholds.false_alarms_per_hour) {
    // Learnt per drive and scaled until their null holds there, these scores have closed-form
    // nulls; a tail fitted to another car's validation would carry that car's tail instead.
    for (DetectorSpec& spec : specs) {
      if (spec.row->drive_null) spec.design = *spec.row->drive_null;
    }
  }
  return specs;
}

namespace {

// The detector with the motion constants and the model's prediction scale it scores under.
DetectorOutput run_with(const DetectorSpec& spec, const DetectorInput& input, const DetectOptions& options,
                        const MotionOptions& motion, double prediction_scale, double gamma_term_m) {
  StepResidualOptions steps;
  steps.gap_policy = options.residuals.gap_policy;
  steps.noise = motion.noise;  // calibrated and CUSUM score in sigmas; the paper detector drops it
  steps.prediction_scale = prediction_scale;
  return spec.row->run({spec, input, options, motion, steps, gamma_term_m});
}

// The drive's motion constants with the sigmas of `spec` scaled for its null check.
MotionOptions for_detector(const DriveCalibration& drive, const DetectorSpec& spec) {
  MotionOptions motion = drive.motion;
  motion.noise = scaled_noise(motion.noise, drive.sigma_scale.*spec.row->sigma_scale);
  return motion;
}

}  // namespace

bool learns_noise_per_drive(const DetectorSpec& spec, const DetectOptions& options) {
  return spec.row->learns_per_drive && options.learning.noise_learning == NoiseLearning::drive;
}

DriveLearningOptions drive_learning_options(const DetectOptions& options) {
  DriveLearningOptions learning;
  learning.learning_moving_s = options.learning.drive_learning_moving_s;
  learning.steps.gap_policy = options.residuals.gap_policy;
  return learning;
}

DetectorOutput run_detector(const DetectorSpec& spec, const DetectorInput& input,
                            const DetectOptions& options, const MotionOptions& motion, double gamma_term_m,
                            const DriveCalibration* learnt_before) {
  if (!learns_noise_per_drive(spec, options))
    return run_with(spec, input, options, motion, 1.0, gamma_term_m);
  if (learnt_before) {
    return run_with(spec, with_can_latency_removed(input, learnt_before->can_latency_s), options,
                    for_detector(*learnt_before, spec), learnt_before->prediction_scale, gamma_term_m);
  }
  const DriveCalibration drive = calibrate_on_drive(input, motion, drive_learning_options(options));
  DetectorOutput output =
      run_with(spec, drive.input, options, for_detector(drive, spec), drive.prediction_scale, gamma_term_m);
  output.first_scored_fix = drive.first_scored_fix;
  for (Eigen::Index i = 0; i < std::min(drive.first_scored_fix, output.score.size()); ++i) {
    output.score[i] = NAN;
    output.alarm[static_cast<std::size_t>(i)] = 0;
  }
  return output;
}

}  // namespace gnssguard
