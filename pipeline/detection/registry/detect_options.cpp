// Reading [detect] from the manifest.
#include "detection/registry/detect_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "detection/thresholds/threshold_rule.hpp"

namespace gnssguard {
namespace {

/// The mode named at `key`, one of `names` (ConfigError listing them otherwise); `fallback` when unset.
template <typename Mode, std::size_t N>
Mode choice(ManifestSection& section, std::string_view key, Mode fallback,
            const std::array<std::pair<std::string_view, Mode>, N>& names) {
  std::vector<std::string> allowed;
  std::string fallback_name;
  for (const auto& [name, mode] : names) {
    allowed.emplace_back(name);
    if (mode == fallback) fallback_name = name;
  }
  const std::string given = section.string(key, fallback_name, allowed);
  for (const auto& [name, mode] : names) {
    if (name == given) return mode;
  }
  throw std::logic_error(fmt::format("{}: \"{}\" passed the manifest check but names no mode", key, given));
}

/// The threshold rule at `key`, parsed once here; `fallback` when unset.
ThresholdRule rule_at(ManifestSection& section, std::string_view key, const ThresholdRule& fallback) {
  if (!section.has(key)) return fallback;
  return parse_threshold_rule(section.string(key, fallback.text), section.key_name(key), section.file());
}

/// ConfigError(manifest_file, "detect.<key>", "<value> is outside [min, max]") unless min <= value <= max
/// (a NaN is outside too): the form ManifestSection's own range checks use.
void check_range(const std::string& manifest_file, std::string_view key, double value, double min,
                 double max) {
  if (!(value >= min && value <= max)) {
    throw ConfigError(manifest_file, fmt::format("detect.{}", key),
                      fmt::format("{} is outside [{}, {}]", value, min, max));
  }
}

}  // namespace

void ResidualOptions::validate(const std::string& manifest_file) const {
  check_range(manifest_file, "gnss_error_m", gnss_error_m, 0.0, 1000.0);
  check_range(manifest_file, "window_s", window_s, 0.1, 60.0);
}

void ThresholdOptions::validate(const std::string& manifest_file) const {
  if (std::find(kPredictionErrorNames.begin(), kPredictionErrorNames.end(), prediction_error) ==
      kPredictionErrorNames.end()) {
    throw ConfigError(
        manifest_file, "detect.prediction_error",
        fmt::format("\"{}\" is not one of {}", prediction_error, fmt::join(kPredictionErrorNames, ", ")));
  }
  if (false_alarms_per_hour) {
    check_range(manifest_file, "false_alarms_per_hour", *false_alarms_per_hour, 1e-9, 1e9);
  }
  check_range(manifest_file, "tail_base_percentile", tail_base_percentile, 50.0, 99.99);
  if (threshold_learning == ThresholdLearning::car && !false_alarms_per_hour) {
    throw ConfigError(manifest_file, "detect.threshold_learning",
                      "\"car\" learns each car's tail at the designed rate: set false_alarms_per_hour");
  }
  check_range(manifest_file, "car_tail_max_factor", car_tail_max_factor, 1.0, 1e9);
  check_range(manifest_file, "car_tail_max_step", car_tail_max_step, 1.0, 1e9);
}

void PoisoningOptions::validate(const std::string& manifest_file) const {
  if (!enabled) return;
  check_range(manifest_file, "poisoning.drift_rate_mps", drift_min_mps, 0.0, 100.0);
  check_range(manifest_file, "poisoning.drift_rate_mps", drift_max_mps, drift_min_mps, 100.0);
  check_range(manifest_file, "poisoning.fraction", fraction, 1e-9, 1.0);
  check_range(manifest_file, "poisoning.onset_s", onset_s, 0.0, 3600.0);
}

void NoiseLearningOptions::validate(const std::string& manifest_file) const {
  check_range(manifest_file, "drive_learning_moving_s", drive_learning_moving_s, 1.0, 3600.0);
  check_range(manifest_file, "drive_learning_segments", drive_learning_segments, 1, 1000);
}

void MonitorSettings::validate(const std::string& manifest_file) const {
  check_range(manifest_file, "monitor_cusum_drift_k", monitor_cusum_drift_k, 0.05, 5.0);
}

void EvaluationOptions::validate(const std::string& manifest_file) const {
  check_range(manifest_file, "roc_points", roc_points, 2, 10000);
  check_range(manifest_file, "caught_before_offset_m", caught_before_offset_m, 0.0, 1e6);
  for (const double budget : equal_false_alarm_per_hour) {
    check_range(manifest_file, "equal_false_alarm_per_hour", budget, 0.0, 1e9);
  }
  poisoning.validate(manifest_file);
}

void DetectOptions::validate(const std::string& manifest_file) const {
  const std::vector<std::string> rows = detector_names();
  for (const std::string& name : detectors) {
    if (std::find(rows.begin(), rows.end(), name) == rows.end()) {
      throw ConfigError(manifest_file, "detect.detectors",
                        fmt::format("\"{}\" is not one of {}", name, fmt::join(rows, ", ")));
    }
  }
  residuals.validate(manifest_file);
  thresholds.validate(manifest_file);
  learning.validate(manifest_file);
  monitor.validate(manifest_file);
  evaluation.validate(manifest_file);
  if (evaluation.poisoning.enabled && thresholds.threshold_learning != ThresholdLearning::car) {
    throw ConfigError(manifest_file, "detect.poisoning",
                      "it poisons the history the car tail learns from: set threshold_learning = \"car\"");
  }
}

namespace {

/// [detect.poisoning], each key checked as it is read (its ranges name "detect.poisoning.<key> (line N)").
PoisoningOptions read_poisoning(ManifestSection table) {
  PoisoningOptions poisoning;
  poisoning.enabled = true;
  if (table.has("drift_rate_mps")) {
    const std::vector<double> rates =
        table.is_array("drift_rate_mps")
            ? table.numbers("drift_rate_mps", {}, 0.0, 100.0)
            : std::vector<double>(1, table.number("drift_rate_mps", 0.0, 0.0, 100.0));
    if (rates.empty() || rates.size() > 2 || rates.front() > rates.back()) {
      throw ConfigError(table.file(), table.key_name("drift_rate_mps"),
                        "give one rate or [min, max] with min <= max, m/s");
    }
    poisoning.drift_min_mps = rates.front();
    poisoning.drift_max_mps = rates.back();
  }
  poisoning.fraction = table.number("fraction", poisoning.fraction, 1e-9, 1.0);
  poisoning.onset_s = table.number("onset_s", poisoning.onset_s, 0.0, 3600.0);
  poisoning.seed = static_cast<std::uint64_t>(table.integer("seed", 1, 0));
  table.finish();
  return poisoning;
}

}  // namespace

DetectOptions DetectOptions::from_manifest(ManifestSection section) {
  DetectOptions options;
  ResidualOptions& residuals = options.residuals;
  ThresholdOptions& thresholds = options.thresholds;
  NoiseLearningOptions& learning = options.learning;
  EvaluationOptions& evaluation = options.evaluation;
  // Types and allowed names are checked as each key is read; ranges by validate() below.
  constexpr double kAny = 1e300;
  constexpr long long kIntMin = std::numeric_limits<int>::min();
  constexpr long long kIntMax = std::numeric_limits<int>::max();
  options.detectors = section.strings("detectors", options.detectors, detector_names());
  residuals.gnss_error_m = section.number("gnss_error_m", residuals.gnss_error_m);
  thresholds.prediction_error =
      section.string("prediction_error", thresholds.prediction_error,
                     std::vector<std::string>(kPredictionErrorNames.begin(), kPredictionErrorNames.end()));
  std::vector<std::string> calibrated_texts;
  for (const ThresholdRule& rule : thresholds.calibrated_rules) calibrated_texts.push_back(rule.text);
  thresholds.calibrated_rules.clear();
  for (const std::string& text : section.strings("calibrated_rules", calibrated_texts)) {
    thresholds.calibrated_rules.push_back(
        parse_threshold_rule(text, section.key_name("calibrated_rules"), section.file()));
  }
  thresholds.cusum_drift_rule = rule_at(section, "cusum_drift_rule", thresholds.cusum_drift_rule);
  thresholds.cusum_threshold_rule = rule_at(section, "cusum_threshold_rule", thresholds.cusum_threshold_rule);
  thresholds.motion_threshold_rule =
      rule_at(section, "motion_threshold_rule", thresholds.motion_threshold_rule);
  residuals.window_s = section.number("window_s", residuals.window_s);
  residuals.gap_policy = choice(section, "gap_policy", residuals.gap_policy, kGapPolicyNames);
  residuals.heading_source = choice(section, "heading_source", residuals.heading_source, kHeadingSourceNames);
  if (section.has("false_alarms_per_hour")) {
    thresholds.false_alarms_per_hour = section.number("false_alarms_per_hour", 1.0);
    // A designed rate replaces these rules: both at once would leave the reader guessing which set a
    // threshold. Whether a key was set is the manifest's to tell, so this check stays here.
    for (const char* rule_key : {"calibrated_rules", "cusum_threshold_rule", "motion_threshold_rule"}) {
      if (section.has(rule_key)) {
        throw ConfigError(section.file(), section.key_name(rule_key),
                          "a threshold rule and false_alarms_per_hour exclude each other: remove one");
      }
    }
  }
  thresholds.tail_base_percentile = section.number("tail_base_percentile", thresholds.tail_base_percentile);
  learning.noise_learning = choice(section, "noise_learning", learning.noise_learning, kNoiseLearningNames);
  learning.drive_learning_moving_s =
      section.number("drive_learning_moving_s", learning.drive_learning_moving_s);
  learning.drive_learning_segments = static_cast<int>(
      section.integer("drive_learning_segments", learning.drive_learning_segments, kIntMin, kIntMax));
  thresholds.threshold_learning =
      choice(section, "threshold_learning", thresholds.threshold_learning, kThresholdLearningNames);
  thresholds.car_tail_max_factor = section.number("car_tail_max_factor", thresholds.car_tail_max_factor);
  thresholds.car_tail_max_step = section.number("car_tail_max_step", thresholds.car_tail_max_step);
  thresholds.car_tail_vetting = section.boolean("car_tail_vetting", thresholds.car_tail_vetting);
  for (const char* key : {"car_tail_max_factor", "car_tail_max_step", "car_tail_vetting"}) {
    if (section.has(key) && thresholds.threshold_learning != ThresholdLearning::car) {
      throw ConfigError(
          section.file(), section.key_name(key),
          "it limits the car tail, which is off: set threshold_learning = \"car\" or remove it");
    }
  }
  options.monitor.monitor_cusum_drift_k =
      section.number("monitor_cusum_drift_k", options.monitor.monitor_cusum_drift_k);
  options.monitor.monitor_continuity =
      choice(section, "monitor_continuity", options.monitor.monitor_continuity, kMonitorContinuityNames);
  if (section.has("gap_policy")) residuals.gap_policy_key = section.key_name("gap_policy");
  evaluation.roc_points =
      static_cast<int>(section.integer("roc_points", evaluation.roc_points, kIntMin, kIntMax));
  evaluation.equal_false_alarm_per_hour =
      section.numbers("equal_false_alarm_per_hour", evaluation.equal_false_alarm_per_hour, -kAny, kAny);
  evaluation.caught_before_offset_m =
      section.number("caught_before_offset_m", evaluation.caught_before_offset_m, -kAny, kAny);
  if (section.has("poisoning")) evaluation.poisoning = read_poisoning(section.table("poisoning"));
  for (ManifestSection table : section.tables("trace")) {
    ExternalTrace trace;
    if (!table.has("file"))
      throw ConfigError(table.file(), table.key_name("file"),
                        "a [[detect.trace]] needs file = \"<route .kml/.gpx/.csv or attacks-layout .h5>\"");
    trace.file = resolve_manifest_path(table.string("file", ""), table.file());
    if (table.has("segment")) trace.segment = static_cast<std::size_t>(table.integer("segment", 0, 0));
    if (table.has("onset_s")) trace.onset_s = table.number("onset_s", 0.0, 0.0);
    trace.name = table.string("name", "");
    table.finish();
    evaluation.traces.push_back(std::move(trace));
  }
  section.finish();
  try {
    options.validate(section.file());
  } catch (const ConfigError& error) {
    // Name the key as the manifest's own checks do, with the line that set it.
    constexpr std::string_view kPrefix = "detect.";
    const std::string_view dataset = error.dataset();
    if (!dataset.starts_with(kPrefix) || !section.has(dataset.substr(kPrefix.size()))) throw;
    const std::string_view key = dataset.substr(kPrefix.size());
    throw ConfigError(error.file(), section.key_name(key), error.reason());
  }
  return options;
}

}  // namespace gnssguard
