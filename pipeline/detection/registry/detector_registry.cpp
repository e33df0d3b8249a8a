// The detector rows: what each detector is, how its threshold is set, and how it runs.
#include "detection/registry/detector_registry.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>
#include <utility>

#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/detectors/motion/motion_detectors.hpp"
#include "detection/detectors/step_distance/step_detectors.hpp"
#include "detection/registry/detect_options.hpp"
#include "detection/registry/detector_spec.hpp"

namespace gnssguard {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A threshold rule as part of a detector id: "percentile:99" -> "p99", "max*1.2" -> "maxx1_2".
std::string rule_id(const std::string& rule) {
  std::string id = rule;
  for (const auto& [from, to] : {std::pair{"percentile:", "p"}, std::pair{"*", "x"}, std::pair{".", "_"}}) {
    for (std::size_t at = id.find(from); at != std::string::npos; at = id.find(from))
      id.replace(at, std::string(from).size(), to);
  }
  return id;
}

/// A spec of `row` with its id, rule text and description; its threshold is set by calibration.
DetectorSpec spec_of(const DetectorRow& row, std::string id, std::string rule_text, std::string description) {
  DetectorSpec spec;
  spec.id = std::move(id);
  spec.row = &row;
  spec.rule_text = std::move(rule_text);
  spec.units = std::string(row.units);
  spec.description = std::move(description);
  spec.threshold = kInfinity;
  return spec;
}

std::vector<DetectorSpec> paper_specs(const DetectorRow& row, const DetectOptions& options,
                                      double gamma_term_m) {
  DetectorSpec spec = spec_of(row, std::string(row.name),
                              fmt::format("gnss_error_m {} + validation {}", options.residuals.gnss_error_m,
                                          options.thresholds.prediction_error),
                              std::string(row.description));
  spec.threshold = options.residuals.gnss_error_m + gamma_term_m;
  return {spec};
}

std::vector<DetectorSpec> calibrated_specs(const DetectorRow& row, const DetectOptions& options, double) {
  if (options.thresholds.false_alarms_per_hour) {  // one designed threshold, not one per rule
    return {spec_of(row, std::string(row.name), "designed",
                    fmt::format("{}, threshold designed for a false-alarm rate", row.description))};
  }
  std::vector<DetectorSpec> specs;
  for (const ThresholdRule& rule : options.thresholds.calibrated_rules) {
    specs.push_back(spec_of(row, fmt::format("{}_{}", row.name, rule_id(rule.text)), rule.text,
                            fmt::format("{}, threshold from clean validation scores", row.description)));
    specs.back().threshold_rule = rule;
  }
  return specs;
}

std::vector<DetectorSpec> cusum_specs(const DetectorRow& row, const DetectOptions& options, double) {
  DetectorSpec spec =
      spec_of(row, std::string(row.name),
              options.thresholds.cusum_drift_rule.text + " / " + options.thresholds.cusum_threshold_rule.text,
              std::string(row.description));
  spec.threshold_rule = options.thresholds.cusum_threshold_rule;
  spec.drift_rule = options.thresholds.cusum_drift_rule;
  return {spec};
}

std::vector<DetectorSpec> motion_specs(const DetectorRow& row, const DetectOptions& options, double) {
  DetectorSpec spec = spec_of(row, std::string(row.name), options.thresholds.motion_threshold_rule.text,
                              std::string(row.description));
  spec.threshold_rule = options.thresholds.motion_threshold_rule;
  return {spec};
}

std::vector<DetectorSpec> monitor_specs(const DetectorRow& row, const DetectOptions& options, double) {
  const std::string rule = options.thresholds.false_alarms_per_hour
                               ? fmt::format("designed {} per hour: clipped window NIS and clipped CUSUMs",
                                             *options.thresholds.false_alarms_per_hour)
                               : options.thresholds.motion_threshold_rule.text;
  DetectorSpec spec = spec_of(row, std::string(row.name), rule, std::string(row.description));
  spec.threshold_rule = options.thresholds.motion_threshold_rule;
  return {spec};
}

DetectorOutput run_paper(const DetectorRun& run) {
  PaperDetectorOptions paper;
  paper.gnss_error_m = run.options.residuals.gnss_error_m;
  paper.prediction_error_m = run.gamma_term_m;
  paper.steps = run.steps;
  return run_paper_detector(run.input, paper);
}

DetectorOutput run_calibrated(const DetectorRun& run) {
  return run_calibrated_detector(run.input, run.steps, run.spec.threshold);
}

DetectorOutput run_cusum(const DetectorRun& run) {
  CusumOptions cusum = run.spec.cusum;
  cusum.steps = run.steps;
  cusum.threshold_m = run.spec.threshold;
  return run_cusum_detector(run.input, cusum);
}

DetectorOutput run_displacement(const DetectorRun& run) {
  return run_displacement_detector(run.input, run.motion, run.spec.threshold);
}

DetectorOutput run_heading(const DetectorRun& run) {
  return run_heading_detector(run.input, run.motion, run.spec.threshold);
}

DetectorOutput run_monitor(const DetectorRun& run) {
  return run_monitor_detector(run.input, run.spec.monitor, run.motion, run.spec.threshold);
}

using enum ThresholdSetting;

// The paper's detector is the reproduction (metres and gamma); the monitor learns per drive itself.
const std::array kRows = {
    DetectorRow{"paper", "m", "|GNSS step - predicted step| > gamma (Dasgupta et al. 2021)", true, "",
                published, std::nullopt, true, false, &SigmaScales::step, paper_specs, run_paper},
    DetectorRow{"calibrated", "sigma", "paper residual / its noise-model sigma", true, "calibrated_rules",
                validation, ThresholdDesign{NullModel::chi, 1.0}, true, true, &SigmaScales::step,
                calibrated_specs, run_calibrated},
    DetectorRow{"cusum", "sigma", "one-sided CUSUM of |step residual| / sigma - k (Page 1954)", true,
                "cusum_threshold_rule", validation, std::nullopt, true, true, &SigmaScales::step, cusum_specs,
                run_cusum},
    DetectorRow{
        "displacement", "sigma",
        "GNSS displacement vector vs dead reckoning (CAN speed, gyro yaw) over window_s, Mahalanobis length",
        true, "motion_threshold_rule", validation, ThresholdDesign{NullModel::chi, 2.0}, false, true,
        &SigmaScales::displacement, motion_specs, run_displacement},
    DetectorRow{"heading", "sigma",
                "GNSS course change vs integrated gyro yaw over window_s, / its noise-model sigma", true,
                "motion_threshold_rule", validation, ThresholdDesign{NullModel::chi, 1.0}, false, true,
                &SigmaScales::heading, motion_specs, run_heading},
    DetectorRow{"monitor", "ratio",
                "EKF consistency monitor (CAN speed, gyro; Tanil et al. 2018): max(windowed NIS, CUSUM) / "
                "its designed threshold",
                false, "motion_threshold_rule", closed_form_fit, std::nullopt, false, false,
                &SigmaScales::step, monitor_specs, run_monitor},
};

}  // namespace

std::span<const DetectorRow> detector_rows() { return kRows; }

const DetectorRow& detector_row(std::string_view name) {
  for (const DetectorRow& row : kRows) {
    if (row.name == name) return row;
  }
  throw std::logic_error(fmt::format("no detector row '{}'", name));
}

std::vector<std::string> detector_names() {
  std::vector<std::string> names;
  for (const DetectorRow& row : kRows) names.emplace_back(row.name);
  return names;
}

std::vector<std::string> default_detector_names() {
  std::vector<std::string> names;
  for (const DetectorRow& row : kRows) {
    if (row.on_by_default) names.emplace_back(row.name);
  }
  return names;
}

DetectorSpec step_residual_spec() { return spec_of(detector_row("calibrated"), "", "", ""); }

}  // namespace gnssguard
