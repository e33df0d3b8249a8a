// Step-distance residual detectors: paper, calibrated and CUSUM.
#include "detection/detectors/step_distance/step_detectors.hpp"

#include <algorithm>
#include <cmath>

namespace gnssguard {

DetectorOutput run_calibrated_detector(const DetectorInput& input, const StepResidualOptions& options,
                                       double threshold_m) {
  DetectorOutput output;
  output.residual = step_residuals_m(input, options);
  output.score = options.noise ? Eigen::VectorXd(scored_step_residuals(input, options).cwiseAbs())
                               : Eigen::VectorXd(output.residual.cwiseAbs());
  output.threshold = threshold_m;
  output.alarm = alarms_above(output.score, threshold_m);
  return output;
}

DetectorOutput run_paper_detector(const DetectorInput& input, const PaperDetectorOptions& options) {
  StepResidualOptions raw = options.steps;
  raw.noise.reset();  // the paper's residual and gamma, in metres: the reproduction
  return run_calibrated_detector(input, raw, options.gamma_m());
}

Eigen::VectorXd cusum_statistic(const Eigen::VectorXd& residual, double drift) {
  Eigen::VectorXd sum(residual.size());
  double s = 0.0;
  for (Eigen::Index i = 0; i < residual.size(); ++i) {
    if (std::isfinite(residual[i])) s = std::max(0.0, s + std::abs(residual[i]) - drift);
    sum[i] = s;
  }
  return sum;
}

DetectorOutput run_cusum_detector(const DetectorInput& input, const CusumOptions& options) {
  DetectorOutput output;
  output.residual = step_residuals_m(input, options.steps);
  output.score = cusum_statistic(scored_step_residuals(input, options.steps), options.drift_m);
  output.threshold = options.threshold_m;
  output.alarm = alarms_above(output.score, options.threshold_m);
  return output;
}

CusumOptions calibrate_cusum(const std::vector<DetectorInput>& clean, const StepResidualOptions& steps,
                             const ThresholdRule& drift_rule, const ThresholdRule& threshold_rule) {
  std::vector<Eigen::VectorXd> residuals;
  Eigen::Index total = 0;
  for (const DetectorInput& input : clean) {
    residuals.push_back(scored_step_residuals(input, steps).cwiseAbs());
    total += residuals.back().size();
  }
  Eigen::VectorXd pooled(total);
  Eigen::Index at = 0;
  for (const Eigen::VectorXd& r : residuals) {
    pooled.segment(at, r.size()) = r;
    at += r.size();
  }
  CusumOptions options;
  options.steps = steps;
  options.drift_m = calibrate_threshold(pooled, drift_rule);
  at = 0;
  for (const Eigen::VectorXd& r : residuals) {
    pooled.segment(at, r.size()) = cusum_statistic(r, options.drift_m);
    at += r.size();
  }
  options.threshold_m = calibrate_threshold(pooled, threshold_rule);
  return options;
}

}  // namespace gnssguard
