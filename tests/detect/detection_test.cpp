// compute_detection on a synthetic drive: one result row per (scenario, detector), and an error
// inside the parallel scenario loop reaches the caller as the stage's error.
#include "detection/evaluation/detection.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "attack/synthetic_drive.hpp"
#include "core/error.hpp"
#include "core/manifest.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "io/route_file.hpp"  // LatLonDeg, which synthetic_drive.hpp uses
#include "stats/distributions.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

DetectionInputs drive_inputs(const testing::DriveOptions& drive_options = {}) {
  DetectionInputs inputs;
  inputs.segments = {testing::synthetic_drive(drive_options)};
  inputs.labels = make_labels(inputs.segments, LabelOptions{}, "detection_test.toml");
  LstmConfig config;
  config.input_features = static_cast<int>(inputs.labels.feature_names.size());
  config.hidden_units = {4};
  inputs.trained.model = initialise_lstm<float>(config, 3);
  inputs.trained.feature_names = inputs.labels.feature_names;
  inputs.trained.normalization_min = inputs.labels.normalization_min;
  inputs.trained.normalization_max = inputs.labels.normalization_max;
  inputs.prediction_error_term_m = 1.0;
  const AlignedSegment& drive = inputs.segments.front();
  for (const char* name : {"shifted", "shifted_late"}) {
    ScenarioTrack scenario{name, "attacks.h5", name, 0, {}};
    scenario.track.lat_deg = drive.lat_deg;
    scenario.track.lon_deg = drive.lon_deg;
    scenario.track.speed_mps = drive.gnss_speed_mps;
    scenario.track.attacked.assign(static_cast<std::size_t>(drive.fix_count()), 0);
    scenario.track.onset_fix = drive.fix_count() - 40;
    for (Eigen::Index i = scenario.track.onset_fix; i < drive.fix_count(); ++i) {
      scenario.track.lat_deg[i] += 0.001;  // ~110 m north from the onset on
      scenario.track.attacked[static_cast<std::size_t>(i)] = 1;
    }
    inputs.tracks.push_back({name, false, scenario});
  }
  return inputs;
}

TEST(ComputeDetection, GivesOneResultRowPerScenarioAndDetector) {
  DetectOptions options;
  options.detectors = {"paper", "cusum"};
  const DetectResult result = compute_detection(drive_inputs(), options);
  ASSERT_EQ(result.detectors.size(), 2u);
  ASSERT_EQ(result.scenarios.size(), 2u);
  EXPECT_EQ(result.results.values.rows(), 4);
  EXPECT_EQ(result.result_scenario,
            (std::vector<std::string>{"shifted", "shifted", "shifted_late", "shifted_late"}));
  EXPECT_EQ(result.result_detector, (std::vector<std::string>{"paper", "cusum", "paper", "cusum"}));
  EXPECT_TRUE(result.detectors[1].drift_m.has_value());
  EXPECT_EQ(result.clean.size(), 2u);
  EXPECT_EQ(result.step_us_median.size(), 2u);
}

// The paper detector is not calibrated, so its first run is inside the parallel scenario loop:
// without parallel_for the error would terminate the process there.
TEST(ComputeDetection, AnErrorInsideTheParallelScenarioLoopReachesTheCaller) {
  DetectOptions options;
  options.detectors = {"paper"};
  DetectionInputs inputs = drive_inputs();
  inputs.tracks.back().track.track.attacked.pop_back();  // scoring its alarms is a DataError
  EXPECT_THROW(compute_detection(inputs, options), DataError);
}

TEST(ComputeDetection, NothingToScoreIsAConfigError) {
  DetectionInputs inputs = drive_inputs();
  inputs.tracks.clear();
  EXPECT_THROW(compute_detection(inputs, DetectOptions{}), ConfigError);
}

TEST(ComputeDetection, ADesignedRateSetsAndRecordsEveryThresholdButThePapers) {
  DetectOptions options;
  options.thresholds.false_alarms_per_hour = 1.0;
  testing::DriveOptions noisy;  // 60 s of validation with receiver noise: dozens of runs above p90
  noisy.duration_s = 300.0;
  noisy.position_noise_m = 0.05;
  options.thresholds.tail_base_percentile = 90.0;
  const DetectResult result = compute_detection(drive_inputs(noisy), options);
  ASSERT_EQ(result.detectors.size(), 5u);  // one designed calibrated detector, not one per rule
  EXPECT_EQ(result.detectors[1].id, "calibrated");
  EXPECT_TRUE(std::isnan(result.detectors[0].designed_false_alarms_per_hour));  // the paper's gamma
  for (std::size_t d = 1; d < result.detectors.size(); ++d) {
    EXPECT_EQ(result.detectors[d].designed_false_alarms_per_hour, 1.0) << result.detectors[d].id;
    EXPECT_THAT(result.detectors[d].threshold_rule, ::testing::StartsWith("designed 1/h"))
        << result.detectors[d].id;
    EXPECT_TRUE(std::isfinite(result.detectors[d].threshold)) << result.detectors[d].id;
  }
  for (const CleanFalseAlarms& clean : result.clean) {
    EXPECT_NEAR(clean.false_alarms_per_hour_upper95,
                poisson_rate_upper_bound(static_cast<std::size_t>(clean.alarm_events), clean.clean_hours),
                1e-9);
  }
}

TEST(ComputeDetection, TooLittleValidationForATailIsAnErrorNamingTheDetector) {
  DetectOptions options;
  options.detectors = {"heading"};
  options.thresholds.false_alarms_per_hour = 1.0;
  options.thresholds.tail_base_percentile = 99.99;  // leaves at most a run or two above the base level
  try {
    compute_detection(drive_inputs(), options);
    FAIL() << "expected a DataError";
  } catch (const DataError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("heading"));
    EXPECT_THAT(error.what(), ::testing::HasSubstr("runs above the base level"));
  }
}

TEST(ComputeDetection, DesignedRateUpperBoundAndControlRoundTripThroughDetectH5) {
  testing::DriveOptions noisy;  // enough validation runs for a tail
  noisy.duration_s = 300.0;
  noisy.position_noise_m = 0.05;
  DetectionInputs inputs = drive_inputs(noisy);
  DetectionTrack control = inputs.tracks.front();  // the clean fixes flagged as attacked: no attack at all
  control.id = "control";
  control.track.name = "no_attack_control";
  control.track.track.lat_deg = inputs.segments.front().lat_deg;
  inputs.tracks.push_back(control);
  DetectOptions options;
  options.detectors = {"paper", "heading"};
  options.thresholds.false_alarms_per_hour = 5.0;
  options.thresholds.tail_base_percentile = 90.0;
  const DetectResult result = compute_detection(inputs, options);
  EXPECT_FALSE(result.scenarios[0].control);
  EXPECT_TRUE(result.scenarios[2].control);
  const testing::ScratchDir dir("detect-fields");
  write_detect_file(dir / "detect.h5", result, Provenance{});
  const DetectResult read = read_detect_file(dir / "detect.h5");
  EXPECT_TRUE(std::isnan(read.detectors[0].designed_false_alarms_per_hour));
  EXPECT_EQ(read.detectors[1].designed_false_alarms_per_hour, 5.0);
  EXPECT_EQ(read.clean[1].false_alarms_per_hour_upper95, result.clean[1].false_alarms_per_hour_upper95);
  EXPECT_TRUE(std::isfinite(read.clean[1].false_alarms_per_hour_upper95));
  for (const ScenarioRecord& scenario : read.scenarios)
    EXPECT_EQ(scenario.control, scenario.id == "control") << scenario.id;  // member order
}

TEST(DetectOptions, ADesignedRateAndAThresholdRuleTogetherAreAConfigError) {
  const Manifest both =
      Manifest::parse("[detect]\nfalse_alarms_per_hour = 1.0\nmotion_threshold_rule = \"max\"\n", "m.toml");
  EXPECT_THROW(DetectOptions::from_manifest(both.section("detect")), ConfigError);
  const Manifest designed =
      Manifest::parse("[detect]\nfalse_alarms_per_hour = 2.0\ntail_base_percentile = 95.0\n", "m.toml");
  const DetectOptions options = DetectOptions::from_manifest(designed.section("detect"));
  EXPECT_EQ(options.thresholds.false_alarms_per_hour, 2.0);
  EXPECT_EQ(options.thresholds.tail_base_percentile, 95.0);
  EXPECT_FALSE(DetectOptions::from_manifest(Manifest::parse("[detect]\n", "m.toml").section("detect"))
                   .thresholds.false_alarms_per_hour);
}

TEST(DetectOptions, TheMonitorsCusumReferenceValueIsReadAndItsRangeChecked) {
  EXPECT_EQ(DetectOptions::from_manifest(Manifest::parse("[detect]\n", "m.toml").section("detect"))
                .monitor.monitor_cusum_drift_k,
            1.0);
  const Manifest half = Manifest::parse("[detect]\nmonitor_cusum_drift_k = 0.5\n", "m.toml");
  EXPECT_EQ(DetectOptions::from_manifest(half.section("detect")).monitor.monitor_cusum_drift_k, 0.5);
  const Manifest zero = Manifest::parse("[detect]\nmonitor_cusum_drift_k = 0.0\n", "m.toml");
  EXPECT_THROW(DetectOptions::from_manifest(zero.section("detect")), ConfigError);
}

}  // namespace
}  // namespace gnssguard
