// Step-distance residual detectors: paper, calibrated and CUSUM.
#include "detect/step_detector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gnssguard {

GapPolicy parse_gap_policy(const std::string& text, const std::string& key) {
  if (text == "skip") return GapPolicy::skip;
  if (text == "scale_prediction") return GapPolicy::scale_prediction;
  if (text == "as_is") return GapPolicy::as_is;
  throw ConfigError("", key, fmt::format("unknown gap policy '{}', expected skip, scale_prediction or as_is", text));
}

Eigen::VectorXd step_residuals_m(const DetectorInput& input, const StepResidualOptions& options) {
  const Eigen::Index n = input.fix_count();
  if (input.predicted_step_m.size() != n) {
    throw DataError("", "predicted_step_m",
                    fmt::format("expected {} predicted steps, got {}", n, input.predicted_step_m.size()));
  }
  Eigen::VectorXd residual = Eigen::VectorXd::Constant(n, NAN);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    double predicted = options.prediction_scale * input.predicted_step_m[i];
    if (input.gap[i]) {
      if (options.gap_policy == GapPolicy::skip) continue;
      if (options.gap_policy == GapPolicy::scale_prediction) predicted *= input.dt_s[i] / options.nominal_dt_s;
    }
    residual[i + 1] = input.gnss_step_m[i] - predicted;  // known when fix i+1 arrives
  }
  return residual;
}

Eigen::VectorXd scored_step_residuals(const DetectorInput& input, const StepResidualOptions& options) {
  Eigen::VectorXd residual = step_residuals_m(input, options);
  if (!options.noise) return residual;
  for (Eigen::Index i = 1; i < residual.size(); ++i) {  // residual i belongs to the step i-1 -> i
    const double speed_mps = 0.5 * (input.can_speed_mps[i - 1] + input.can_speed_mps[i]);
    residual[i] /= step_residual_sigma_m(*options.noise, speed_mps, input.dt_s[i - 1]);
  }
  return residual;
}

DetectorOutput run_calibrated_detector(const DetectorInput& input, const StepResidualOptions& options,
                                       double threshold_m) {
  DetectorOutput output;
  output.residual = step_residuals_m(input, options);
  output.score = options.noise ? Eigen::VectorXd(scored_step_residuals(input, options).cwiseAbs()) : Eigen::VectorXd(output.residual.cwiseAbs());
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
