// Per-drive calibration of the motion and step detectors.
#include "detection/noise/drive_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.hpp"
#include "detection/detectors/motion/motion_detectors.hpp"
#include "detection/noise/noise_fit.hpp"
#include "signal/interpolate.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

constexpr double kNoThreshold = std::numeric_limits<double>::infinity();
// The floor of the fitted CAN-to-fix timing error, s: CAN speed comes every 12 ms and the fixes'
// times are whole milliseconds, so no fit knows the latency better than a few milliseconds.
constexpr double kTimingErrorFloorS = 0.005;

// The last fix of the learning stretch: where the moving time of the steps before it reaches
// learning_moving_s; -1 when the drive never does.
Eigen::Index learning_stretch_end(const DetectorInput& input, double standstill_speed_mps,
                                  double learning_moving_s) {
  double moving_s = 0.0;
  for (Eigen::Index k = 0; k + 1 < input.fix_count(); ++k) {
    if (0.5 * (input.can_speed_mps[k] + input.can_speed_mps[k + 1]) >= standstill_speed_mps)
      moving_s += input.dt_s[k];
    if (moving_s >= learning_moving_s) return k + 1;
  }
  return -1;
}

double predicted_distance_scale(const DetectorInput& input, Eigen::Index last) {
  if (input.predicted_step_m.size() != input.fix_count()) return 1.0;
  double gnss_m = 0.0, predicted_m = 0.0;
  for (Eigen::Index k = 0; k < last; ++k) {
    if (input.gap[static_cast<std::size_t>(k)] || !std::isfinite(input.predicted_step_m[k]) ||
        !std::isfinite(input.gnss_step_m[k]))
      continue;
    gnss_m += input.gnss_step_m[k];
    predicted_m += input.predicted_step_m[k];
  }
  return predicted_m > 0.0 ? gnss_m / predicted_m : 1.0;
}

NoiseModel at_least(const NoiseModel& learnt, const NoiseModel& floor) {
  NoiseModel out = learnt;
  out.position_white_m = std::max(learnt.position_white_m, floor.position_white_m);
  out.position_walk_m2ps = std::max(learnt.position_walk_m2ps, floor.position_walk_m2ps);
  out.position_drift_mps = std::max(learnt.position_drift_mps, floor.position_drift_mps);
  out.speed_scale_error = std::max(learnt.speed_scale_error, floor.speed_scale_error);
  out.gyro_noise_rad_per_sqrt_s = std::max(learnt.gyro_noise_rad_per_sqrt_s, floor.gyro_noise_rad_per_sqrt_s);
  out.gyro_bias_error_radps = std::max(learnt.gyro_bias_error_radps, floor.gyro_bias_error_radps);
  out.gyro_scale_error = std::max(learnt.gyro_scale_error, floor.gyro_scale_error);
  return out;
}

// Along-track displacement residuals over fixes [0, last] with latency_s removed, and the speed
// change over each window (standing windows left out: their "along" is no dead-reckoning error).
struct AlongResiduals {
  std::vector<double> along_m, speed_change_mps;
  double cost() const {
    double sum = 0.0;
    for (double a : along_m) sum += a * a;
    return sum;
  }
};
AlongResiduals along_residuals(const DetectorInput& input, const MotionOptions& training, Eigen::Index last,
                               double latency_s) {
  const DetectorInput stretch = fix_stretch(with_can_latency_removed(input, latency_s), 0, last);
  MotionOptions motion = training;
  motion.speed_scale = fit_speed_scale(stretch, 0, last);
  const DisplacementResiduals r = displacement_residuals(stretch, motion);
  AlongResiduals out;
  for (Eigen::Index i = 0; i < r.along_m.size(); ++i) {
    if (!std::isfinite(r.along_m[i]) || !(r.distance_m[i] >= 1.0)) continue;
    out.along_m.push_back(r.along_m[i]);
    out.speed_change_mps.push_back(r.speed_change_mps[i]);
  }
  return out;
}

struct LatencyFit {
  double latency_s = 0.0;
  double timing_error_s = 0.0;
};

// The latency of the grid that fits best, 0 unless it fits 5 % better than none (a stretch at
// constant speed cannot tell latencies apart). What is left is bounded by the regression of the
// along-track residual on the speed change: its slope (the grid's own error) and twice its standard
// error, with the windows' overlap counted (window / epoch residuals per independent one). A
// stretch without speed changes leaves the whole latency range as the error.
LatencyFit fit_can_latency(const DetectorInput& input, const MotionOptions& training, Eigen::Index last,
                           const DriveLearningOptions& options) {
  LatencyFit fit{0.0, options.max_latency_s};
  try {
    const AlongResiduals none = along_residuals(input, training, last, 0.0);
    AlongResiduals best = none;
    double best_cost = none.cost();
    const auto steps = static_cast<int>(std::lround(options.max_latency_s / options.latency_step_s));
    for (int step = -steps; step <= steps; ++step) {
      if (step == 0) continue;  // `none`
      const double latency_s = step * options.latency_step_s;
      AlongResiduals candidate = along_residuals(input, training, last, latency_s);
      const double cost = candidate.cost();
      if (cost < best_cost) fit.latency_s = latency_s, best_cost = cost, best = std::move(candidate);
    }
    if (!(best_cost < 0.95 * none.cost())) fit.latency_s = 0.0, best = none;
    const AlongResiduals& r = best;
    double xx = 0.0, xy = 0.0;
    for (std::size_t i = 0; i < r.along_m.size(); ++i)
      xx += r.speed_change_mps[i] * r.speed_change_mps[i], xy += r.speed_change_mps[i] * r.along_m[i];
    if (r.along_m.size() < 3 || !(xx > 0.0)) return fit;
    const double slope_s = xy / xx;
    double residual_m2 = 0.0;
    for (std::size_t i = 0; i < r.along_m.size(); ++i) {
      const double e = r.along_m[i] - slope_s * r.speed_change_mps[i];
      residual_m2 += e * e;
    }
    const double epoch_s = input.dt_s.head(last).mean();
    const double independent = std::max(epoch_s / training.window_s, 1e-3);
    const double standard_error_s =
        std::sqrt(residual_m2 / static_cast<double>(r.along_m.size() - 1) / (xx * independent));
    fit.timing_error_s = std::clamp(std::hypot(slope_s, 2.0 * standard_error_s), kTimingErrorFloorS,
                                    std::max(options.max_latency_s, kTimingErrorFloorS));
  } catch (const DataError&) {
  }
  return fit;
}

// The factor that brings the largest of `scores` (the finite ones, pooled) down to the median
// largest of as many null scores, the length of `dof` standard normals: the design puts the
// threshold far out in the null's tail, which the largest score probes and a percentile does not.
// 1 when it is already below or there are too few scores.
double sigma_scale_for(const std::vector<Eigen::VectorXd>& scores, double dof) {
  double largest = 0.0, count = 0.0;
  for (const Eigen::VectorXd& part : scores) {
    for (double x : part) {
      if (!std::isfinite(x)) continue;
      largest = std::max(largest, std::abs(x));
      ++count;
    }
  }
  if (count < 100.0) return 1.0;
  const double null_largest = std::sqrt(chi_square_upper_quantile(std::log(2.0) / count, dof));
  return std::max(1.0, largest / null_largest);
}

SigmaScales sigma_scales(const std::vector<DetectorInput>& learning, const MotionOptions& motion,
                         double prediction_scale, const DriveLearningOptions& options) {
  std::vector<Eigen::VectorXd> step, displacement, heading;
  StepResidualOptions steps = options.steps;
  steps.noise = motion.noise;
  steps.prediction_scale = prediction_scale;
  for (const DetectorInput& input : learning) {
    if (input.fix_count() < 2) continue;
    if (input.predicted_step_m.size() == input.fix_count())
      step.push_back(scored_step_residuals(input, steps));
    displacement.push_back(run_displacement_detector(input, motion, kNoThreshold).score);
    heading.push_back(run_heading_detector(input, motion, kNoThreshold).score);
  }
  return {sigma_scale_for(step, 1.0), sigma_scale_for(displacement, 2.0), sigma_scale_for(heading, 1.0)};
}

}  // namespace

Eigen::VectorXd read_later(const Eigen::VectorXd& t_s, const Eigen::VectorXd& value, double latency_s) {
  if (latency_s == 0.0 || value.size() != t_s.size() || t_s.size() == 0) return value;
  Eigen::VectorXd out = interpolate_linear_sorted(t_s, value, (t_s.array() + latency_s).matrix());
  for (Eigen::Index i = 0; i < out.size(); ++i) {  // beyond either end: the nearest reading
    if (std::isnan(out[i])) out[i] = value[t_s[i] + latency_s < t_s[0] ? 0 : t_s.size() - 1];
  }
  return out;
}

DetectorInput with_can_latency_removed(const DetectorInput& input, double latency_s) {
  DetectorInput out = input;
  out.can_speed_mps = read_later(input.t_boot_s, input.can_speed_mps, latency_s);
  return out;
}

DriveCalibration calibrate_on_drive(const DetectorInput& input, const MotionOptions& training,
                                    const DriveLearningOptions& options) {
  const Eigen::Index last =
      learning_stretch_end(input, training.noise.standstill_speed_mps, options.learning_moving_s);
  if (last < 0) {
    DriveCalibration never;
    never.input = input;
    never.motion = training;
    never.first_scored_fix = input.fix_count();
    return never;
  }
  DriveCalibration drive = calibrate_on_segments({fix_stretch(input, 0, last)}, training, options);
  drive.input = with_can_latency_removed(input, drive.can_latency_s);
  drive.first_scored_fix = last + 1;
  return drive;
}

DriveCalibration calibrate_on_segments(const std::vector<DetectorInput>& earlier,
                                       const MotionOptions& training, const DriveLearningOptions& options) {
  if (earlier.empty()) throw DataError("", "learning stretch", "expected at least one segment to learn on");
  const DetectorInput& latest = earlier.back();
  const Eigen::Index last = latest.fix_count() - 1;
  DriveCalibration drive;
  drive.motion = training;
  const LatencyFit can = fit_can_latency(latest, training, last, options);
  drive.can_latency_s = can.latency_s;
  std::vector<DetectorInput> corrected;
  for (const DetectorInput& segment : earlier)
    corrected.push_back(with_can_latency_removed(segment, drive.can_latency_s));
  drive.prediction_scale = predicted_distance_scale(corrected.back(), last);
  // Each piece is fitted where the stretch allows and keeps the training value where it does not
  // (a DataError here says the stretch is too short for that piece, not that the input is bad).
  try {
    drive.motion.speed_scale = fit_speed_scale(corrected.back(), 0, last);
  } catch (const DataError&) {
  }
  if (latest.has_gyro() && training.heading_source == HeadingSource::gyro) {
    try {
      drive.motion.gyro_bias_radps = estimate_gyro_bias_radps(corrected.back(), drive.motion, 0, last);
    } catch (const DataError&) {
    }
  }
  try {
    drive.motion.noise =
        at_least(fit_noise_model(corrected, drive.motion, {}, training.noise).model, training.noise);
  } catch (const DataError&) {
  }
  drive.motion.noise.timing_error_s = can.timing_error_s;
  drive.motion.noise.hold_release_m = std::max(training.noise.hold_release_m, options.hold_release_m);
  drive.sigma_scale = sigma_scales(corrected, drive.motion, drive.prediction_scale, options);
  return drive;
}

}  // namespace gnssguard
