// The displacement and heading detectors: their residuals' Mahalanobis length and |residual| / sigma.
#include "detection/detectors/motion/motion_detectors.hpp"

#include <cmath>
#include <numbers>
#include <utility>

namespace gnssguard {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

DetectorOutput finish(Eigen::VectorXd residual, Eigen::VectorXd score, double threshold) {
  DetectorOutput output{std::move(residual), std::move(score), {}, threshold};
  output.alarm = alarms_above(output.score, threshold);
  return output;
}

}  // namespace

DetectorOutput run_displacement_detector(const DetectorInput& input, const MotionOptions& options,
                                         double threshold) {
  const DisplacementResiduals r = displacement_residuals(input, options);
  const NoiseModel& noise = options.noise;
  Eigen::VectorXd residual = Eigen::VectorXd::Constant(input.fix_count(), NAN), score = residual;
  for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
    if (!std::isfinite(r.along_m[i])) continue;
    residual[i] = std::hypot(r.along_m[i], r.cross_m[i]);
    // A window that starts standing may hold the receiver's release jump.
    const bool starts_standing = input.can_speed_mps[i] - r.speed_change_mps[i] < noise.standstill_speed_mps;
    const double release_m2 = starts_standing ? noise.hold_release_m * noise.hold_release_m : 0.0;
    if (r.distance_m[i] < noise.standstill_speed_mps * options.window_s) {
      // Standing: the GNSS displacement itself (along = |gnss| - ~0) against the fixes' own noise.
      score[i] = std::abs(r.along_m[i]) /
                 std::sqrt(position_difference_variance_m2(noise, options.window_s) + release_m2);
      continue;
    }
    const DisplacementSigma sigma =
        displacement_residual_sigma_m(noise, r.distance_m[i], options.window_s, options.course_baseline_s,
                                      r.turn_rad[i], r.speed_change_mps[i]);
    score[i] = std::hypot(r.along_m[i] / std::sqrt(sigma.along_m * sigma.along_m + release_m2),
                          r.cross_m[i] / sigma.cross_m);
  }
  return finish(residual, score, threshold);
}

DetectorOutput run_heading_detector(const DetectorInput& input, const MotionOptions& options,
                                    double threshold) {
  const HeadingResiduals r = heading_residuals(input, options);
  Eigen::VectorXd residual = r.residual_rad * kDegPerRad, score = residual;
  for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
    if (!std::isfinite(r.residual_rad[i])) continue;
    score[i] = std::abs(r.residual_rad[i]) /
               heading_residual_sigma_rad(options.noise, r.start_speed_mps[i], r.end_speed_mps[i],
                                          options.course_baseline_s, options.window_s, r.turn_rad[i]);
  }
  return finish(residual, score, threshold);
}

}  // namespace gnssguard
