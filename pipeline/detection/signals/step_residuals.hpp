// The step-distance residual |GNSS step - predicted step| the step detectors score
// (detectors/step_distance/), and what a dropped epoch does to it.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "detection/signals/detector_io.hpp"
#include "detection/signals/noise_model.hpp"

namespace gnssguard {

/// What to do with a dropped epoch (gap flag, dt about 2x nominal), where a model that does not
/// know dt predicts a nominal-length step. Either way a clean gap never raises an alarm.
enum class GapPolicy {
  skip,              ///< no residual on gap steps (NaN, never alarms; CUSUM holds its value) -- default
  scale_prediction,  ///< predicted step x dt / nominal_dt_s (for models without a dt feature)
  as_is,             ///< the prediction already accounts for dt (a model with dt as a feature)
};

/// The manifest names of the gap policies ([detect] gap_policy).
inline constexpr std::array<std::pair<std::string_view, GapPolicy>, 3> kGapPolicyNames{
    {{"skip", GapPolicy::skip},
     {"scale_prediction", GapPolicy::scale_prediction},
     {"as_is", GapPolicy::as_is}}};

/// Its manifest name.
std::string_view gap_policy_name(GapPolicy policy);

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

}  // namespace gnssguard
