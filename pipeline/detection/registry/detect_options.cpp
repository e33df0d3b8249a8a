// Reading [detect] from the manifest.
#include "detection/registry/detect_options.hpp"

#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "detection/thresholds/threshold_rule.hpp"

namespace gnssguard {

DetectOptions DetectOptions::from_manifest(ManifestSection section) {
  DetectOptions options;
  options.detectors = section.strings("detectors", options.detectors, detector_names());
  options.gnss_error_m = section.number("gnss_error_m", options.gnss_error_m, 0.0, 1000.0);
  options.prediction_error = section.string("prediction_error", options.prediction_error, {"max", "p50", "p90", "p95", "p99", "p99_9"});
  options.calibrated_rules = section.strings("calibrated_rules", options.calibrated_rules);
  for (const auto& rule : options.calibrated_rules) parse_threshold_rule(rule, section.key_name("calibrated_rules"));
  options.cusum_drift_rule = section.string("cusum_drift_rule", options.cusum_drift_rule);
  parse_threshold_rule(options.cusum_drift_rule, section.key_name("cusum_drift_rule"));
  options.cusum_threshold_rule = section.string("cusum_threshold_rule", options.cusum_threshold_rule);
  parse_threshold_rule(options.cusum_threshold_rule, section.key_name("cusum_threshold_rule"));
  options.motion_threshold_rule = section.string("motion_threshold_rule", options.motion_threshold_rule);
  parse_threshold_rule(options.motion_threshold_rule, section.key_name("motion_threshold_rule"));
  options.window_s = section.number("window_s", options.window_s, 0.1, 60.0);
  options.gap_policy = section.string("gap_policy", options.gap_policy, {"skip", "scale_prediction", "as_is"});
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
  options.noise_learning = section.string("noise_learning", options.noise_learning, {"training", "drive"});
  options.drive_learning_moving_s = section.number("drive_learning_moving_s", options.drive_learning_moving_s, 1.0, 3600.0);
  options.drive_learning_segments = static_cast<int>(section.integer("drive_learning_segments", options.drive_learning_segments, 1, 1000));
  options.threshold_learning = section.string("threshold_learning", options.threshold_learning, {"none", "car"});
  if (options.threshold_learning == "car" && !options.false_alarms_per_hour) {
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
