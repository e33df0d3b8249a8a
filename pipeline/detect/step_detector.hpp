// Detectors on the step-distance residual |GNSS step - predicted step|: the paper's fixed gamma
// (Dasgupta et al., TRB 2021, Section 3.3: gamma = GNSS error 1.5 m + the model's maximum absolute
// error, on its test set; gnssguard takes the validation split's), the same residual with a threshold calibrated on clean data, and a one-sided
// CUSUM of it (Page, "Continuous inspection schemes", Biometrika 1954) that accumulates slow drifts.
#pragma once

#include <optional>
#include <vector>

#include "detect/detector.hpp"
#include "detect/threshold.hpp"
#include "noise/noise_model.hpp"

namespace gnssguard {

/// What to do with a dropped epoch (gap flag, dt about 2x nominal), where a model that does not
/// know dt predicts a nominal-length step. Either way a clean gap never raises an alarm.
enum class GapPolicy {
  skip,              ///< no residual on gap steps (NaN, never alarms; CUSUM holds its value) -- default
  scale_prediction,  ///< predicted step x dt / nominal_dt_s (for models without a dt feature)
  as_is,             ///< the prediction already accounts for dt (a model with dt as a feature)
};

GapPolicy parse_gap_policy(const std::string& text, const std::string& key = "gap_policy");

struct StepResidualOptions {
  GapPolicy gap_policy = GapPolicy::skip;
  double nominal_dt_s = 0.1;  ///< u-blox epoch on comma2k19, s
  /// When set, the calibrated and CUSUM detectors score residual / step_residual_sigma_m (in
  /// sigmas) instead of metres. The paper's detector never uses it: it is the reproduction.
  std::optional<NoiseModel> noise;
  /// Multiplies the model's predicted step: the drive's own scale of it (DriveCalibration), 1 for
  /// the training car's.
  double prediction_scale = 1.0;
};

/// GNSS step - predicted step, m, of the step *ending* at fix i (i-1 -> i): a detector can only
/// judge a step when its second fix arrives, so an alarm at fix i is raised on receiving fix i and a
/// jump alarms on the first spoofed fix. NaN at fix 0 and after skipped gap steps.
/// Throws DataError when the input has no predicted_step_m.
Eigen::VectorXd step_residuals_m(const DetectorInput& input, const StepResidualOptions& options);

/// step_residuals_m divided by step_residual_sigma_m(options.noise, CAN speed, dt) of each step
/// when options.noise is set (dimensionless), else step_residuals_m itself (m).
Eigen::VectorXd scored_step_residuals(const DetectorInput& input, const StepResidualOptions& options);

struct PaperDetectorOptions {
  double gnss_error_m = 1.5;          ///< the paper's assumed GNSS positioning error
  double prediction_error_m = 0.065;  ///< validation max (or a percentile) of |prediction error|; default: the paper's test max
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
  double drift_m = 0.05;      ///< k: the part of |residual| a clean drive produces anyway (sigmas when steps.noise is set)
  double threshold_m = 0.5;   ///< h: alarm when the sum exceeds it (likewise)
  StepResidualOptions steps;
};

/// S_i = max(0, S_{i-1} + |r_i| - k), S_-1 = 0, r = scored_step_residuals; alarm where S_i > h. S is not reset by an alarm,
/// so a persistent attack keeps alarming (one alarm event). Skipped steps leave S unchanged.
DetectorOutput run_cusum_detector(const DetectorInput& input, const CusumOptions& options);

/// The CUSUM statistic of |residual| with drift k (NaN entries hold the previous value).
Eigen::VectorXd cusum_statistic(const Eigen::VectorXd& residual, double drift);

/// Calibrates k and h on clean drives: k = drift_rule of all clean |residual| (e.g. a high
/// percentile, so clean steps rarely add to S), then h = threshold_rule of the clean CUSUM
/// statistic run with that k (e.g. its max times a margin, so no clean drive alarms).
CusumOptions calibrate_cusum(const std::vector<DetectorInput>& clean, const StepResidualOptions& steps,
                             const ThresholdRule& drift_rule, const ThresholdRule& threshold_rule);

}  // namespace gnssguard
