// Detectors on the step-distance residual |GNSS step - predicted step|: the paper's fixed gamma
// (Dasgupta et al., TRB 2021, Section 3.3: gamma = GNSS error 1.5 m + the model's maximum absolute
// error, on its test set; gnssguard takes the validation split's), the same residual with a threshold
// calibrated on clean data, and a one-sided CUSUM of it (Page, "Continuous inspection schemes", Biometrika
// 1954) that accumulates slow drifts.
#pragma once

#include <vector>

#include "detection/signals/detector_io.hpp"
#include "detection/signals/step_residuals.hpp"
#include "detection/thresholds/threshold_rule.hpp"

namespace gnssguard {

struct PaperDetectorOptions {
  double gnss_error_m = 1.5;  ///< the paper's assumed GNSS positioning error
  double prediction_error_m =
      0.065;  ///< validation max (or a percentile) of |prediction error|; default: the paper's test max
  StepResidualOptions steps;
  double gamma_m() const { return gnss_error_m + prediction_error_m; }
};

/// The paper's detector: alarm where |residual| > gamma.
DetectorOutput run_paper_detector(const DetectorInput& input, const PaperDetectorOptions& options);

/// |scored_step_residuals| with a given threshold (from calibrate_threshold on clean residuals);
/// the output's residual is the raw one, m.
DetectorOutput run_calibrated_detector(const DetectorInput& input, const StepResidualOptions& options,
                                       double threshold_m);

struct CusumOptions {
  double drift_m =
      0.05;  ///< k: the part of |residual| a clean drive produces anyway (sigmas when steps.noise is set)
  double threshold_m = 0.5;  ///< h: alarm when the sum exceeds it (likewise)
  StepResidualOptions steps;
};

/// S_i = max(0, S_{i-1} + |r_i| - k), S_-1 = 0, r = scored_step_residuals; alarm where S_i > h. S is not
/// reset by an alarm, so a persistent attack keeps alarming (one alarm event). Skipped steps leave S
/// unchanged.
DetectorOutput run_cusum_detector(const DetectorInput& input, const CusumOptions& options);

/// The CUSUM statistic of |residual| with drift k (NaN entries hold the previous value).
Eigen::VectorXd cusum_statistic(const Eigen::VectorXd& residual, double drift);

/// Calibrates k and h on clean drives: k = drift_rule of all clean |residual| (e.g. a high
/// percentile, so clean steps rarely add to S), then h = threshold_rule of the clean CUSUM
/// statistic run with that k (e.g. its max times a margin, so no clean drive alarms).
CusumOptions calibrate_cusum(const std::vector<DetectorInput>& clean, const StepResidualOptions& steps,
                             const ThresholdRule& drift_rule, const ThresholdRule& threshold_rule);

}  // namespace gnssguard
