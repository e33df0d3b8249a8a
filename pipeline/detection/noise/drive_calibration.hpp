// Per-drive calibration: the constants the motion and step detectors divide by (CAN latency and
// scale, gyro bias, the noise model and how far its null holds) are learnt on the drive's own
// earlier driving, instead of being the training car's: on another car the training car's noise
// model is 2 to 31 times too tight at every speed (docs/detection-history.md, "Transfer on the
// 1260-segment layout"). A route's first segment learns on its own first stretch of moving driving
// and scores after it; a later segment learns on the segments before it. Why and what it costs:
// docs/noise-models.md, "Noise learnt per drive".
#pragma once

#include <vector>

#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"
#include "detection/signals/step_residuals.hpp"

namespace gnssguard {

struct DriveLearningOptions {
  /// Moving driving (CAN speed at or above the noise model's standstill speed) the drive learns
  /// on before its detectors score: a few seconds fit noise parameters poorly, a minute leaves a
  /// one-minute segment unscored.
  double learning_moving_s = 30.0;
  /// CAN latencies tried, -max..+max s: the one whose dead reckoning fits the learning stretch's
  /// GNSS displacement best is taken out of the CAN speed. It is the CAN's lag minus the fixes' own
  /// (a logger can date fixes 0.2 s late, another car's CAN runs 60 ms late); left in, it is an
  /// along-track residual of latency x the speed change, which no noise term has.
  double max_latency_s = 0.4;
  double latency_step_s = 0.02;
  /// The hold release a drive's receiver is assumed to have (NoiseModel::hold_release_m): a
  /// learning stretch rarely holds a release to measure, and a receiver's static hold releases
  /// within a metre (the monitor's standstill_position_sigma_m is the same prior).
  double hold_release_m = 0.3;
  /// How the step residuals are formed (gap policy), for the step detectors' null check.
  StepResidualOptions steps;
};

/// Per detector, the factor its sigmas are multiplied by so that the largest of its scores on the
/// learning driving is no larger than the median largest of as many scores of its null: the model
/// form leaves out some of what a real receiver and gyro do (the quantised fixes' uniform error, a
/// phone's wobble), and a minute of driving fits the rest unsteadily.
struct SigmaScales {
  double step = 1.0;          ///< |step residual| / sigma against |N(0, 1)|
  double displacement = 1.0;  ///< Mahalanobis length against chi with 2 degrees of freedom
  double heading = 1.0;       ///< |heading residual| / sigma against |N(0, 1)|
};

struct DriveCalibration {
  /// The drive's input with its CAN latency removed (calibrate_on_drive only).
  DetectorInput input;
  double can_latency_s =
      0.0;  ///< how late CAN speed is against the fixes, s (negative: the fixes are the later)
  /// The training constants, with the drive's own CAN speed scale, gyro bias and noise model where
  /// its learning stretch could fit them. No noise parameter is set below the training car's.
  MotionOptions motion;
  /// Scale of the model's predicted step on this drive: GNSS distance / predicted distance over the
  /// learning stretch (the model learnt the training car's CAN, which reads differently here).
  double prediction_scale = 1.0;
  SigmaScales sigma_scale;
  /// The fixes before it are the learning stretch, which its own fit cannot judge: not scored.
  /// fix_count() when the drive never moves for learning_moving_s.
  Eigen::Index first_scored_fix = 0;
};

/// `value` (sampled at `t_s`) read latency_s later, earlier for a negative latency: linear
/// interpolation, the nearest reading beyond either end.
Eigen::VectorXd read_later(const Eigen::VectorXd& t_s, const Eigen::VectorXd& value, double latency_s);

/// `input` with CAN speed read latency_s later (t_boot_s is its clock).
DetectorInput with_can_latency_removed(const DetectorInput& input, double latency_s);

/// Learns the drive's constants on its first options.learning_moving_s of moving driving.
/// Pieces its stretch cannot fit (no gyro, too few courses or samples) keep the training values.
DriveCalibration calibrate_on_drive(const DetectorInput& input, const MotionOptions& training,
                                    const DriveLearningOptions& options);

/// Learns a drive's constants on its earlier segments (whole, oldest first): the CAN latency,
/// speed scale and gyro bias on the latest, which is closest to what follows, the noise model on
/// all of them, which a minute of urban driving fits unsteadily. Scoring may start at the next
/// segment's first fix (first_scored_fix 0; `input` is left empty).
DriveCalibration calibrate_on_segments(const std::vector<DetectorInput>& earlier,
                                       const MotionOptions& training, const DriveLearningOptions& options);

}  // namespace gnssguard
