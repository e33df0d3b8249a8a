// One drive scored by a registry detector: the registry's own spec and run (detector_spec.hpp),
// with the threshold designed from the detector's closed-form null on that drive, since one drive
// has no clean validation drives to fit a tail to.
#include "gnssguard/score_detector.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "api/drive_conversion.hpp"
#include "api/monitor_conversion.hpp"
#include "core/error.hpp"
#include "detection/detectors/monitor/monitor_fit.hpp"
#include "detection/detectors/step_distance/step_detectors.hpp"
#include "detection/registry/detect_options.hpp"
#include "detection/registry/detector_spec.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"

namespace gnssguard::api {

std::vector<std::string> detector_names() { return gnssguard::detector_names(); }

namespace {

void check_options(const std::string& detector, const DetectorScoringOptions& options) {
  const std::vector<std::string> names = gnssguard::detector_names();
  if (std::find(names.begin(), names.end(), detector) == names.end()) {
    throw ConfigError(
        "", "detector",
        fmt::format("'{}' is not a detector of the registry ({})", detector, fmt::join(names, ", ")));
  }
  if (!(options.false_alarms_per_hour > 0.0) || !std::isfinite(options.false_alarms_per_hour)) {
    throw ConfigError(
        "", "false_alarms_per_hour",
        fmt::format("must be a finite rate > 0 per hour, got {}", options.false_alarms_per_hour));
  }
  if (std::isnan(options.threshold) ? false : !std::isfinite(options.threshold)) {
    throw ConfigError("", "threshold", fmt::format("must be finite (or unset), got {}", options.threshold));
  }
}

}  // namespace

DetectorScores score_drive_with(const Drive& drive, const std::string& detector,
                                const DetectorScoringOptions& options) {
  check_options(detector, options);
  const DetectorRow& row = detector_row(detector);
  DetectorInput input = to_detector_input(drive);
  if (row.needs_lstm) {
    if (options.predicted_step_m.size() != drive.fix_count()) {
      throw ConfigError(drive.source, "predicted_step_m",
                        fmt::format("detector '{}' scores the GNSS step against a predicted step: give "
                                    "one per fix ({}), got {}",
                                    detector, drive.fix_count(), options.predicted_step_m.size()));
    }
    input.predicted_step_m = Eigen::Map<const Eigen::VectorXd>(
        options.predicted_step_m.data(), static_cast<Eigen::Index>(options.predicted_step_m.size()));
  }

  DetectOptions detect;
  detect.detectors = {detector};
  detect.thresholds.false_alarms_per_hour = options.false_alarms_per_hour;
  detect.learning.noise_learning = NoiseLearning::drive;  // one drive: it learns its own constants
  const double gamma_term_m = PaperDetectorOptions{}.prediction_error_m;
  std::vector<DetectorSpec> specs = detector_specs(detect, gamma_term_m);
  DetectorSpec& spec = specs.front();  // with a designed rate every row gives one spec

  const double fix_rate = naming_file(drive.source, [&] { return fix_rate_hz({input}); });
  if (row.threshold_setting == ThresholdSetting::closed_form_fit) {
    // Both of the monitor's statistics have closed-form nulls; it scores their ratio, alarm at 1.
    spec.monitor = to_library(options.monitor);
    spec.monitor.thresholds =
        monitor_thresholds_for_rate(spec.monitor, options.false_alarms_per_hour, fix_rate);
    spec.threshold = 1.0;
    spec.rule_text = fmt::format("designed {}/h: clipped window NIS and clipped CUSUMs at {:.4g} fixes/s",
                                 options.false_alarms_per_hour, fix_rate);
  } else if (row.threshold_setting == ThresholdSetting::validation) {
    if (row.rule_key == "cusum_threshold_rule") {
      if (!std::isfinite(options.cusum_drift) || !std::isfinite(options.threshold)) {
        throw ConfigError("", "threshold",
                          "detector 'cusum' has no closed-form null (detect fits its tail to clean "
                          "validation drives): give its threshold and cusum_drift, in sigmas");
      }
      spec.cusum.drift_m = options.cusum_drift;
    } else {
      DesignInputs design;
      design.false_alarms_per_hour = options.false_alarms_per_hour;
      design.fixes_per_hour = 3600.0 * fix_rate;
      spec.threshold = design_threshold(spec.design, design, spec.id);
      spec.rule_text = fmt::format("designed {}/h: chi({}) after the drive's null check at {:.4g} fixes/s",
                                   options.false_alarms_per_hour, spec.design.degrees_of_freedom, fix_rate);
    }
  }
  if (std::isfinite(options.threshold)) {
    spec.threshold = options.threshold;
    spec.rule_text = "given";
  }

  MotionOptions motion;
  motion.window_s = detect.residuals.window_s;
  const DetectorOutput output =
      naming_file(drive.source, [&] { return run_detector(spec, input, detect, motion, gamma_term_m); });
  DetectorScores scores;
  scores.detector = detector;
  scores.score.assign(output.score.data(), output.score.data() + output.score.size());
  scores.alarm = output.alarm;
  scores.threshold = spec.threshold;
  scores.threshold_rule = spec.rule_text;
  scores.units = spec.units;
  scores.first_scored_fix = static_cast<std::size_t>(output.first_scored_fix);
  return scores;
}

}  // namespace gnssguard::api
