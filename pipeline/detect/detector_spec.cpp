// Building the detector list from [detect] and dispatching to each detector.
#include "detect/detector_spec.hpp"

#include <fmt/format.h>

#include <utility>

#include "detect/detect_stage.hpp"
#include "monitor/monitor_detector.hpp"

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
                       "|GNSS step - predicted step| > gamma (Dasgupta et al. 2021)", options.gnss_error_m + gamma_term_m, {}, {}, {}});
    } else if (name == "calibrated" && options.false_alarms_per_hour) {  // one designed threshold, not one per rule
      specs.push_back({"calibrated", DetectorKind::calibrated, "designed", "sigma",
                       "paper residual / its noise-model sigma, threshold designed for a false-alarm rate", kInfinity, {}, {}, {}});
    } else if (name == "calibrated") {
      for (const auto& rule : options.calibrated_rules) {
        specs.push_back({"calibrated_" + rule_id(rule), DetectorKind::calibrated, rule, "sigma",
                         "paper residual / its noise-model sigma, threshold from clean validation scores", kInfinity, {}, {}, {}});
      }
    } else if (name == "cusum") {
      specs.push_back({"cusum", DetectorKind::cusum, options.cusum_drift_rule + " / " + options.cusum_threshold_rule, "sigma",
                       "one-sided CUSUM of |step residual| / sigma - k (Page 1954)", kInfinity, {}, {}, {}});
    } else if (name == "displacement") {
      specs.push_back({"displacement", DetectorKind::displacement, options.motion_threshold_rule, "sigma",
                       "GNSS displacement vector vs dead reckoning (CAN speed, gyro yaw) over window_s, Mahalanobis length", kInfinity, {}, {}, {}});
    } else if (name == "monitor") {
      const std::string rule = options.false_alarms_per_hour ? fmt::format("designed {} per hour: chi-square window NIS and Siegmund CUSUMs", *options.false_alarms_per_hour)
                                                             : options.motion_threshold_rule;
      specs.push_back({"monitor", DetectorKind::monitor, rule, "ratio",
                       "EKF consistency monitor (CAN speed, gyro; Tanil et al. 2018): max(windowed NIS, CUSUM) / its designed threshold",
                       kInfinity, {}, {}, {}});
    } else if (name == "heading") {
      specs.push_back({"heading", DetectorKind::heading, options.motion_threshold_rule, "sigma",
                       "GNSS course change vs integrated gyro yaw over window_s, / its noise-model sigma", kInfinity, {}, {}, {}});
    }
  }
  return specs;
}

DetectorOutput run_detector(const DetectorSpec& spec, const DetectorInput& input, const DetectOptions& options,
                            const MotionOptions& motion, double gamma_term_m) {
  StepResidualOptions steps;
  steps.gap_policy = parse_gap_policy(options.gap_policy, "detect.gap_policy");
  steps.noise = motion.noise;  // calibrated and CUSUM score in sigmas; the paper detector drops it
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

}  // namespace gnssguard
