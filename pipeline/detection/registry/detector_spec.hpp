// The detectors detect runs, as the manifest names them, and running one on a drive.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/detectors/step_distance/step_detectors.hpp"
#include "detection/noise/drive_calibration.hpp"
#include "detection/registry/detector_registry.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"
#include "detection/thresholds/designed_threshold.hpp"
#include "detection/thresholds/threshold_rule.hpp"

namespace gnssguard {

struct DetectOptions;

/// One detector: its row, how its threshold is set, and (after calibration) the threshold.
struct DetectorSpec {
  std::string id;
  const DetectorRow* row = nullptr;
  std::string rule_text;
  std::string units;
  std::string description;
  double threshold = std::numeric_limits<double>::infinity();
  CusumOptions cusum;
  /// Its null model for [detect] false_alarms_per_hour, and the rate its threshold was designed for.
  ThresholdDesign design;
  MonitorOptions monitor;  ///< the consistency monitor's fit and thresholds (the monitor's row)
  /// With [detect] threshold_learning = "car": per clean drive segment, what its scores are divided
  /// by so that its car's earlier routes' tail meets the designed rate (thresholds/car_tail.hpp); empty: 1.
  std::vector<double> score_scale_of_segment;
  /// The rule its threshold is calibrated with on the clean validation scores; absent: none.
  std::optional<ThresholdRule> threshold_rule;
  /// The rule its CUSUM drift k is calibrated with; absent: it has no drift.
  std::optional<ThresholdRule> drift_rule;

  /// The step detectors see the LSTM prediction, so their latency includes it.
  bool uses_lstm() const { return row->needs_lstm; }
};

/// The detectors of [detect] detectors, one calibrated detector per calibrated rule. The paper's
/// threshold is gnss_error_m + the prediction-error term; the others are set by calibration.
std::vector<DetectorSpec> detector_specs(const DetectOptions& options, double gamma_term_m);

/// Whether `spec` learns its speed scale, gyro bias and noise on each drive ([detect] noise_learning =
/// "drive").
bool learns_noise_per_drive(const DetectorSpec& spec, const DetectOptions& options);

/// The drive learning options of [detect].
DriveLearningOptions drive_learning_options(const DetectOptions& options);

/// Runs one detector on one drive. A detector that learns per drive scores no fix of its learning
/// stretch (NaN, no alarm) and says where scoring starts (DetectorOutput::first_scored_fix), unless
/// its drive learnt before this segment (`learnt_before`): then it scores every fix with those
/// constants.
DetectorOutput run_detector(const DetectorSpec& spec, const DetectorInput& input,
                            const DetectOptions& options, const MotionOptions& motion, double gamma_term_m,
                            const DriveCalibration* learnt_before = nullptr);

}  // namespace gnssguard
