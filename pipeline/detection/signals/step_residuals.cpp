// The step-distance residual and the gap policy it is formed under.
#include "detection/signals/step_residuals.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gnssguard {

std::string_view gap_policy_name(GapPolicy policy) {
  for (const auto& [name, value] : kGapPolicyNames) {
    if (value == policy) return name;
  }
  return "unknown";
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
      if (options.gap_policy == GapPolicy::scale_prediction)
        predicted *= input.dt_s[i] / options.nominal_dt_s;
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

}  // namespace gnssguard
