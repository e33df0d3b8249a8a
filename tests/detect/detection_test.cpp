// compute_detection on a synthetic drive: one result row per (scenario, detector), and an error
// inside the parallel scenario loop reaches the caller as the stage's error.
#include <gtest/gtest.h>

#include "attack/route_file.hpp"  // LatLonDeg, which synthetic_drive.hpp uses
#include "attack/synthetic_drive.hpp"
#include "core/error.hpp"
#include "detect/detect_stage.hpp"
#include "detect/detection.hpp"

namespace gnssguard {
namespace {

DetectionInputs drive_inputs() {
  DetectionInputs inputs;
  inputs.segments = {testing::synthetic_drive()};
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
  EXPECT_EQ(result.result_scenario, (std::vector<std::string>{"shifted", "shifted", "shifted_late", "shifted_late"}));
  EXPECT_EQ(result.result_detector, (std::vector<std::string>{"paper", "cusum", "paper", "cusum"}));
  EXPECT_TRUE(result.detectors[1].drift_m.has_value());
  EXPECT_EQ(result.clean.size(), 2u);
  EXPECT_EQ(result.step_us_median.size(), 2u);
}

// The paper detector is not calibrated, so its first run is inside the parallel scenario loop:
// without parallel_for the bad option would terminate the process there.
TEST(ComputeDetection, AnErrorInsideTheParallelScenarioLoopReachesTheCaller) {
  DetectOptions options;
  options.detectors = {"paper"};
  options.gap_policy = "not_a_policy";
  EXPECT_THROW(compute_detection(drive_inputs(), options), ConfigError);
}

TEST(ComputeDetection, NothingToScoreIsAConfigError) {
  DetectionInputs inputs = drive_inputs();
  inputs.tracks.clear();
  EXPECT_THROW(compute_detection(inputs, DetectOptions{}), ConfigError);
}

}  // namespace
}  // namespace gnssguard
