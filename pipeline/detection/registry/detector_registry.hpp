// The detectors detect runs: one row per detector, with everything detect needs to know about it.
// Adding a detector is its folder under detectors/, one row in detector_registry.cpp, its tests
// and its docs (docs/design.md, "How to add a detector"). Only the rows know which detector is
// which: the rest of detect reads their fields.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "detection/noise/drive_calibration.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"
#include "detection/signals/step_residuals.hpp"
#include "detection/thresholds/designed_threshold.hpp"

namespace gnssguard {

struct DetectOptions;
struct DetectorSpec;

/// How detect sets a detector's threshold on the clean drives.
enum class ThresholdSetting {
  published,        ///< its own published rule (the paper's gamma), never recalibrated
  closed_form_fit,  ///< fitted on the training split, its thresholds in closed form for the rate
  validation,       ///< its threshold rule on the clean validation scores, or designed for the rate
};

/// One run of a detector on one drive: the spec (threshold, CUSUM and monitor settings), the
/// drive, and the constants it scores under (the training car's, or the drive's own).
struct DetectorRun {
  const DetectorSpec& spec;
  const DetectorInput& input;
  const DetectOptions& options;
  const MotionOptions& motion;
  const StepResidualOptions& steps;
  double gamma_term_m = 0.0;  ///< evaluate's prediction-error term of the paper's gamma
};

struct DetectorRow {
  std::string_view name;         ///< in [detect] detectors, and its detect.h5 id (or the id's prefix)
  std::string_view units;        ///< of its score
  std::string_view description;  ///< detect.h5's /detectors/<id> description (its threshold's origin follows)
  bool on_by_default;            ///< in [detect] detectors when the manifest does not list them
  /// The [detect] key of its threshold rule; empty: it has none (its threshold is published).
  std::string_view rule_key;
  ThresholdSetting threshold_setting;
  /// Its null model for false_alarms_per_hour when it learns its noise per drive (normalised and
  /// null-checked on the drive); absent: an empirical tail fitted to its validation scores.
  std::optional<ThresholdDesign> drive_null;
  bool needs_lstm;        ///< reads the model's predicted step (its latency includes the LSTM's)
  bool learns_per_drive;  ///< with noise_learning = "drive", scores under the drive's own constants
  double SigmaScales::*sigma_scale;  ///< the drive's null-check factor its sigmas take
  /// Its detectors for `options`: one, or (calibrated) one per threshold rule.
  std::vector<DetectorSpec> (*specs)(const DetectorRow& row, const DetectOptions& options,
                                     double gamma_term_m);
  DetectorOutput (*run)(const DetectorRun& run);
};

/// Every detector, in the order detect.h5 lists the defaults.
std::span<const DetectorRow> detector_rows();

/// The row named `name`; std::logic_error for another name (the manifest accepts only the rows').
const DetectorRow& detector_row(std::string_view name);

/// The names [detect] detectors accepts, and the ones it runs when not set.
std::vector<std::string> detector_names();
std::vector<std::string> default_detector_names();

/// The detector whose clean validation scores set a CUSUM's drift k: |step residual| in sigmas,
/// scored as the calibrated detector scores it.
DetectorSpec step_residual_spec();

}  // namespace gnssguard
