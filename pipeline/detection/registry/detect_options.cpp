// Reading [detect] from the manifest.
#include "detection/registry/detect_options.hpp"

#include <fmt/format.h>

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

}  // namespace

DetectOptions DetectOptions::from_manifest(ManifestSection section) {
  DetectOptions options;
  options.detectors = section.strings("detectors", options.detectors, detector_names());
  options.gnss_error_m = section.number("gnss_error_m", options.gnss_error_m, 0.0, 1000.0);
  options.prediction_error = section.string("prediction_error", options.prediction_error, {"max", "p50", "p90", "p95", "p99", "p99_9"});
  std::vector<std::string> calibrated_texts;
  for (const ThresholdRule& rule : options.calibrated_rules) calibrated_texts.push_back(rule.text);
  options.calibrated_rules.clear();
  for (const std::string& text : section.strings("calibrated_rules", calibrated_texts)) {
    options.calibrated_rules.push_back(parse_threshold_rule(text, section.key_name("calibrated_rules"), section.file()));
  }
  options.cusum_drift_rule = rule_at(section, "cusum_drift_rule", options.cusum_drift_rule);
  options.cusum_threshold_rule = rule_at(section, "cusum_threshold_rule", options.cusum_threshold_rule);
  options.motion_threshold_rule = rule_at(section, "motion_threshold_rule", options.motion_threshold_rule);
  options.window_s = section.number("window_s", options.window_s, 0.1, 60.0);
  options.gap_policy = choice(section, "gap_policy", options.gap_policy, kGapPolicyNames);
  if (section.has("false_alarms_per_hour")) {
    options.false_alarms_per_hour = section.number("false_alarms_per_hour", 1.0, 1e-9, 1e9);
    // A designed rate replaces these rules: both at once would leave the reader guessing which set a threshold.
    for (const char* rule_key : {"calibrated_rules", "cusum_threshold_rule", "motion_threshold_rule"}) {
      if (section.has(rule_key)) {
        throw ConfigError(section.file(), section.key_name(rule_key), "a threshold rule and false_alarms_per_hour exclude each other: remove one");
      }
    }
  }
  options.tail_base_percentile = section.number("tail_base_percentile", options.tail_base_percentile, 50.0, 99.99);
  options.noise_learning = choice(section, "noise_learning", options.noise_learning, kNoiseLearningNames);
  options.drive_learning_moving_s = section.number("drive_learning_moving_s", options.drive_learning_moving_s, 1.0, 3600.0);
  options.drive_learning_segments = static_cast<int>(section.integer("drive_learning_segments", options.drive_learning_segments, 1, 1000));
  options.threshold_learning = choice(section, "threshold_learning", options.threshold_learning, kThresholdLearningNames);
  if (options.threshold_learning == ThresholdLearning::car && !options.false_alarms_per_hour) {
    throw ConfigError(section.file(), section.key_name("threshold_learning"), "\"car\" learns each car's tail at the designed rate: set false_alarms_per_hour");
  }
  options.monitor_cusum_drift_k = section.number("monitor_cusum_drift_k", options.monitor_cusum_drift_k, 0.05, 5.0);
  if (section.has("gap_policy")) options.gap_policy_key = section.key_name("gap_policy");
  options.roc_points = static_cast<int>(section.integer("roc_points", options.roc_points, 2, 10000));
  options.equal_false_alarm_per_hour = section.numbers("equal_false_alarm_per_hour", options.equal_false_alarm_per_hour, 0.0, 1e9);
  for (ManifestSection table : section.tables("trace")) {
    ExternalTrace trace;
    if (!table.has("file")) throw ConfigError(table.file(), table.key_name("file"), "a [[detect.trace]] needs file = \"<route .kml/.gpx/.csv or attacks-layout .h5>\"");
    trace.file = resolve_manifest_path(table.string("file", ""), table.file());
    if (table.has("segment")) trace.segment = static_cast<std::size_t>(table.integer("segment", 0, 0));
    if (table.has("onset_s")) trace.onset_s = table.number("onset_s", 0.0, 0.0);
    trace.name = table.string("name", "");
    table.finish();
    options.traces.push_back(std::move(trace));
  }
  section.finish();
  return options;
}

}  // namespace gnssguard
