// [detect]: the settings of the detect stage, read and checked once at the manifest; which
// detectors it runs are rows of the registry (detector_registry.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/manifest.hpp"
#include "detection/registry/detector_registry.hpp"
#include "detection/signals/motion_residuals.hpp"
#include "detection/signals/step_residuals.hpp"
#include "detection/thresholds/threshold_rule.hpp"
#include "detection/tracks/external_trace.hpp"

namespace gnssguard {

/// [detect] noise_learning: where the sigma-scored detectors take their noise model from.
enum class NoiseLearning { training, drive };
inline constexpr std::array<std::pair<std::string_view, NoiseLearning>, 2> kNoiseLearningNames{
    {{"training", NoiseLearning::training}, {"drive", NoiseLearning::drive}}};

/// [detect] monitor_continuity: one monitor per segment, or one through each route's segments in order.
enum class MonitorContinuity { segment, route };
inline constexpr std::array<std::pair<std::string_view, MonitorContinuity>, 2> kMonitorContinuityNames{
    {{"segment", MonitorContinuity::segment}, {"route", MonitorContinuity::route}}};

/// [detect] threshold_learning: whether each car's tail rescales its scores.
enum class ThresholdLearning { none, car };
inline constexpr std::array<std::pair<std::string_view, ThresholdLearning>, 2> kThresholdLearningNames{
    {{"none", ThresholdLearning::none}, {"car", ThresholdLearning::car}}};

// [detect] is split by concern below; each field is named as its flat manifest key, so that a
// field and the key that sets it are found by the same name. Each part's validate() throws one
// form, ConfigError(manifest_file, "detect.<key>", reason), as Ceres' Solver::Options::IsValid
// checks every field in one place; from_manifest calls DetectOptions::validate.

/// How the step residuals are formed (signals/step_residuals.hpp).
struct ResidualOptions {
  double gnss_error_m = 1.5;  ///< paper: u-blox M8 2.5 m, 40% better with Laika
  double window_s = 1.0;      ///< displacement/heading window
  /// scale_prediction: predicted step x dt / 0.1 s, so a spoofer cannot hide a jump in a dropped
  /// epoch, which "skip" would leave unchecked; as_is for a model with dt as a feature. Unless the
  /// manifest sets it, run_detect derives it from the model's features (gap_policy_for_model.hpp).
  GapPolicy gap_policy = GapPolicy::scale_prediction;
  std::string gap_policy_key;  ///< the manifest key that set gap_policy; empty: derived from the model
  /// heading_source: where the displacement, heading and monitor detectors take their heading rate
  /// from: "gyro" (the steering model on a drive without one, as before), "steering", or "fused"
  /// (every source the drive has, detection/heading/heading_fusion.hpp).
  HeadingSource heading_source = HeadingSource::gyro;

  void validate(const std::string& manifest_file) const;
};

/// [detect] prediction_error: evaluate's threshold term.
inline constexpr std::array<std::string_view, 6> kPredictionErrorNames{"max", "p50", "p90",
                                                                       "p95", "p99", "p99_9"};

/// How each detector's threshold is set.
struct ThresholdOptions {
  std::string prediction_error = "max";  ///< evaluate's threshold term: max, p50, p90, p95, p99, p99_9
  /// One calibrated detector each.
  std::vector<ThresholdRule> calibrated_rules = {parse_threshold_rule("max"),
                                                 parse_threshold_rule("percentile:99")};
  ThresholdRule cusum_drift_rule = parse_threshold_rule("percentile:95");
  ThresholdRule cusum_threshold_rule = parse_threshold_rule("max*1.2");
  ThresholdRule motion_threshold_rule = parse_threshold_rule("max*1.2");  ///< displacement, heading, monitor
  /// A designed false-alarm rate (alarm events per clean hour): every detector but the paper's sets
  /// its threshold from a model of its null distribution for it (thresholds/designed_threshold.hpp)
  /// instead of calibrated_rules, cusum_threshold_rule and motion_threshold_rule; the monitor's two
  /// thresholds follow from it in closed form (monitor_thresholds_for_rate). Absent: the rules.
  std::optional<double> false_alarms_per_hour;
  /// The base level u of the peaks-over-threshold fit, as a percentile of the clean validation scores.
  double tail_base_percentile = 97.5;
  /// "none", or "car": each route's scores are divided by how far its car's earlier routes' tail
  /// exceeds the designed threshold (thresholds/car_tail.hpp); needs false_alarms_per_hour.
  ThresholdLearning threshold_learning = ThresholdLearning::none;
  /// With "car": the largest factor (car_tail_max_factor), the largest ratio by which it moves from
  /// one route to the next (car_tail_max_step), and whether a segment that alarmed is left out of
  /// later histories (car_tail_vetting); thresholds/car_tail.hpp.
  double car_tail_max_factor = 2.0;
  double car_tail_max_step = 1.1;
  bool car_tail_vetting = true;

  void validate(const std::string& manifest_file) const;
};

/// Where the calibrated, cusum, displacement and heading detectors take their CAN latency and
/// scale, gyro bias and noise model from.
struct NoiseLearningOptions {
  /// "training" (the training split's fit, for every drive) or "drive" (the drive's own earlier
  /// driving; noise/drive_calibration.hpp, docs/noise-models.md).
  NoiseLearning noise_learning = NoiseLearning::training;
  /// A route's first segment learns on this much of its own moving driving.
  double drive_learning_moving_s = 30.0;
  int drive_learning_segments = 10;  ///< a later segment learns on up to this many segments before it

  void validate(const std::string& manifest_file) const;
};

/// What [detect] sets of the consistency monitor; the fit sets the rest (MonitorOptions).
struct MonitorSettings {
  double monitor_cusum_drift_k = 1.0;  ///< the monitor's CUSUM reference value, sigmas (docs/noise-models.md)
  /// "segment": a new monitor on every segment; "route": one monitor through a route's segments of
  /// one split in time order, restarted at a gap or a segment out of order (evaluation/route_runs.hpp).
  MonitorContinuity monitor_continuity = MonitorContinuity::segment;

  void validate(const std::string& manifest_file) const;
};

/// [detect.poisoning]: an attacker who spoofs small cross-track drifts on some of the attacked car's
/// earlier drives, so that the car tail learns a higher threshold (evaluation/history_poisoning.hpp).
/// Only the histories the car tail learns from see them; the clean false alarms and the attacks are
/// scored as without it.
struct PoisoningOptions {
  bool enabled = false;  ///< the table is present
  /// Each poisoned segment drifts at a rate drawn uniformly in [min, max] (one value: that rate).
  double drift_min_mps = 0.1;
  double drift_max_mps = 0.5;
  double fraction = 0.25;  ///< of the attacked cars' segments before their last attacked one
  double onset_s = 10.0;   ///< into each poisoned segment
  std::uint64_t seed = 1;  ///< which segments, and their rates

  void validate(const std::string& manifest_file) const;
};

/// What is scored and written besides each detector's alarms.
struct EvaluationOptions {
  int roc_points = 40;
  /// Common false-alarm budgets (alarm events per clean test hour): every detector's threshold is
  /// also set to the lowest one meeting each budget on the clean test fixes, and the attacks are
  /// scored again there, so detectors are compared at equal false-alarm rates (/equal_far).
  std::vector<double> equal_false_alarm_per_hour = {0.0};
  /// Drawn onsets count as caught early when the alarm comes while the fake is still closer than
  /// this to the truth (about a lane width: the criterion) (/onsets).
  double caught_before_offset_m = 3.5;
  /// [[detect.trace]]: external spoofed tracks, scored next to attacks.h5's scenarios.
  std::vector<ExternalTrace> traces;
  PoisoningOptions poisoning;

  void validate(const std::string& manifest_file) const;
};

/// [detect].
struct DetectOptions {
  std::vector<std::string> detectors = default_detector_names();  ///< rows of registry/detector_registry.cpp
  ResidualOptions residuals;
  ThresholdOptions thresholds;
  NoiseLearningOptions learning;
  MonitorSettings monitor;
  EvaluationOptions evaluation;

  /// Every part's validate(), and that each detector names a registry row.
  void validate(const std::string& manifest_file) const;
  /// Reads [detect] (unknown keys are errors), then validate().
  static DetectOptions from_manifest(ManifestSection section);
};

}  // namespace gnssguard
