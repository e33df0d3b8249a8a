// Detectors that check the *direction* of GNSS motion against the vehicle's own sensors over a
// short window: the displacement detector (GNSS displacement against dead reckoning) and the
// heading detector (GNSS course change against integrated yaw), on signals/motion_residuals.hpp.
#pragma once

#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"

namespace gnssguard {

/// Residual = the displacement residual's length, m; score = its Mahalanobis length under
/// options.noise (displacement_residual_sigma_m along and across, chi with 2 dof clean). At
/// standstill (dead-reckoned speed below noise.standstill_speed_mps) the rule is that the fix must
/// not move beyond its noise: score = GNSS displacement / sqrt(position_difference_variance_m2).
DetectorOutput run_displacement_detector(const DetectorInput& input, const MotionOptions& options,
                                         double threshold);

/// Residual = the heading residual, deg (wrapped to +-180); score = |residual| /
/// heading_residual_sigma_rad under options.noise. NaN where no course exists.
DetectorOutput run_heading_detector(const DetectorInput& input, const MotionOptions& options,
                                    double threshold);

}  // namespace gnssguard
