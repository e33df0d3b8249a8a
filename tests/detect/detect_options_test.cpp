// [detect]'s one validate(): a bad value of each key it checks is one ConfigError naming the
// manifest and detect.<key>, read from a manifest (with the key's line) or set in code.
#include "detection/registry/detect_options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/manifest.hpp"

namespace gnssguard {
namespace {

struct BadValue {
  std::string key;
  std::string line;    ///< the [detect] line that sets it
  std::string reason;  ///< a part of the message
};

TEST(DetectOptionsValidate, ABadValueOfEachKeyIsOneConfigErrorNamingTheManifestAndTheKey) {
  const std::vector<BadValue> cases = {
      {"detectors", "detectors = [\"nope\"]", "\"nope\""},
      {"gnss_error_m", "gnss_error_m = -1.0", "-1 is outside [0, 1000]"},
      {"window_s", "window_s = 0.0", "0 is outside [0.1, 60]"},
      {"prediction_error", "prediction_error = \"p42\"", "\"p42\""},
      {"false_alarms_per_hour", "false_alarms_per_hour = 0.0", "0 is outside [1e-09, 1000000000]"},
      {"tail_base_percentile", "tail_base_percentile = 10.0", "10 is outside [50, 99.99]"},
      {"threshold_learning", "threshold_learning = \"car\"", "set false_alarms_per_hour"},
      {"drive_learning_moving_s", "drive_learning_moving_s = 0.5", "0.5 is outside [1, 3600]"},
      {"drive_learning_segments", "drive_learning_segments = 0", "0 is outside [1, 1000]"},
      {"monitor_cusum_drift_k", "monitor_cusum_drift_k = 0.0", "0 is outside [0.05, 5]"},
      {"monitor_continuity", "monitor_continuity = \"hours\"", "\"hours\""},
      {"roc_points", "roc_points = 1", "1 is outside [2, 10000]"},
      {"equal_false_alarm_per_hour", "equal_false_alarm_per_hour = [0.0, -1.0]",
       "-1 is outside [0, 1000000000]"},
  };
  for (const BadValue& bad : cases) {
    const Manifest manifest = Manifest::parse("[detect]\n" + bad.line + "\n", "m.toml");
    try {
      DetectOptions::from_manifest(manifest.section("detect"));
      ADD_FAILURE() << bad.line << ": no error";
    } catch (const ConfigError& error) {
      EXPECT_EQ(error.file(), "m.toml") << bad.line;
      EXPECT_EQ(error.dataset(), "detect." + bad.key + " (line 2)") << bad.line;
      EXPECT_NE(error.reason().find(bad.reason), std::string::npos) << bad.line << ": " << error.reason();
    }
  }
}

TEST(DetectOptionsValidate, OptionsSetInCodeAreCheckedUnderTheirManifestKey) {
  const std::vector<std::pair<std::string, std::function<void(DetectOptions&)>>> cases = {
      {"detectors", [](DetectOptions& o) { o.detectors = {"nope"}; }},
      {"gnss_error_m", [](DetectOptions& o) { o.residuals.gnss_error_m = NAN; }},
      {"window_s", [](DetectOptions& o) { o.residuals.window_s = 100.0; }},
      {"prediction_error", [](DetectOptions& o) { o.thresholds.prediction_error = "p42"; }},
      {"false_alarms_per_hour", [](DetectOptions& o) { o.thresholds.false_alarms_per_hour = -1.0; }},
      {"tail_base_percentile", [](DetectOptions& o) { o.thresholds.tail_base_percentile = 100.0; }},
      {"threshold_learning",
       [](DetectOptions& o) { o.thresholds.threshold_learning = ThresholdLearning::car; }},
      {"drive_learning_moving_s", [](DetectOptions& o) { o.learning.drive_learning_moving_s = 0.0; }},
      {"drive_learning_segments", [](DetectOptions& o) { o.learning.drive_learning_segments = 0; }},
      {"monitor_cusum_drift_k", [](DetectOptions& o) { o.monitor.monitor_cusum_drift_k = 10.0; }},
      {"roc_points", [](DetectOptions& o) { o.evaluation.roc_points = 0; }},
      {"equal_false_alarm_per_hour",
       [](DetectOptions& o) { o.evaluation.equal_false_alarm_per_hour = {-1.0}; }},
  };
  DetectOptions{}.validate("m.toml");  // the defaults pass
  for (const auto& [key, spoil] : cases) {
    DetectOptions options;
    spoil(options);
    try {
      options.validate("m.toml");
      ADD_FAILURE() << key << ": no error";
    } catch (const ConfigError& error) {
      EXPECT_EQ(error.file(), "m.toml") << key;
      EXPECT_EQ(error.dataset(), "detect." + key);
    }
  }
}

TEST(DetectOptions, MonitorContinuityIsPerSegmentUnlessTheManifestSaysRoute) {
  const auto read = [](const std::string& lines) {
    return DetectOptions::from_manifest(Manifest::parse("[detect]\n" + lines, "m.toml").section("detect"))
        .monitor.monitor_continuity;
  };
  EXPECT_EQ(read(""), MonitorContinuity::segment);
  EXPECT_EQ(read("monitor_continuity = \"route\"\n"), MonitorContinuity::route);
  EXPECT_EQ(read("monitor_continuity = \"segment\"\n"), MonitorContinuity::segment);
}

}  // namespace
}  // namespace gnssguard
