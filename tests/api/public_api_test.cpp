// The public API (include/gnssguard/) is the library seen through value types: its defaults are the
// library's, its monitor scores exactly as the library's does, and its readers return what the
// library's readers read.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "align/align.hpp"
#include "api/monitor_conversion.hpp"
#include "core/provenance.hpp"
#include "detection/detectors/monitor/drive_monitor.hpp"
#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"
#include "gnssguard/gnssguard.hpp"
#include "ingest/segment_reader.hpp"
#include "schema/detect_file.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

void expect_same_score(const api::MonitorScore& ours, const MonitorScore& library, std::size_t fix) {
  EXPECT_EQ(ours.evaluated, library.evaluated) << "fix " << fix;
  EXPECT_EQ(ours.nis, library.nis) << "fix " << fix;
  EXPECT_EQ(ours.whitened_along, library.whitened[0]) << "fix " << fix;
  EXPECT_EQ(ours.whitened_cross, library.whitened[1]) << "fix " << fix;
  EXPECT_EQ(ours.windowed_nis, library.windowed_nis) << "fix " << fix;
  EXPECT_EQ(ours.cusum, library.cusum) << "fix " << fix;
  EXPECT_EQ(ours.score, library.score) << "fix " << fix;
  EXPECT_EQ(ours.alarm, library.alarm) << "fix " << fix;
}

TEST(PublicApi, MonitorOptionsDefaultToTheLibrarysDefaults) {
  const MonitorOptions library;
  const MonitorOptions round_trip = api::to_library(api::MonitorOptions());
  EXPECT_EQ(round_trip.noise.position_white_m, library.noise.position_white_m);
  EXPECT_EQ(round_trip.noise.standstill_speed_mps, library.noise.standstill_speed_mps);
  EXPECT_EQ(round_trip.initial_heading_sigma_rad, library.initial_heading_sigma_rad);
  EXPECT_EQ(round_trip.nis_window_fixes, library.nis_window_fixes);
  EXPECT_EQ(round_trip.warmup_fixes, library.warmup_fixes);
  EXPECT_EQ(round_trip.gyro_wobble_candidates_radps, library.gyro_wobble_candidates_radps);
  EXPECT_EQ(round_trip.noise_selection_fixes, library.noise_selection_fixes);
  EXPECT_EQ(round_trip.thresholds.windowed_nis, library.thresholds.windowed_nis);
}

TEST(PublicApi, ThresholdsForARateAreTheLibrarysAndARateOfZeroIsRefused) {
  const api::MonitorOptions options;
  const api::MonitorThresholds ours = api::monitor_thresholds_for_rate(options, 1.0, 10.0);
  const MonitorThresholds library = monitor_thresholds_for_rate(MonitorOptions{}, 1.0, 10.0);
  EXPECT_EQ(ours.windowed_nis, library.windowed_nis);
  EXPECT_EQ(ours.cusum, library.cusum);
  EXPECT_THROW(api::monitor_thresholds_for_rate(options, 0.0, 10.0), std::runtime_error);
}

struct RealDrive {
  api::Drive drive;
  AlignedSegment segment;
};

const RealDrive& real_drive() {
  static const RealDrive real = [] {
    AlignedSegmentSummary summary;
    RealDrive r{api::read_segment_drive(testing::real_segment_dir()),
                align_segment(read_segment(testing::real_segment_dir()), AlignOptions{}, summary)};
    return r;
  }();
  return real;
}

TEST(PublicApi, ASegmentFolderReadsAsAlignAlignsIt) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const RealDrive& r = real_drive();
  ASSERT_EQ(r.drive.fix_count(), static_cast<std::size_t>(r.segment.fix_count()));
  for (Eigen::Index i = 0; i < r.segment.fix_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    ASSERT_EQ(r.drive.lat_deg[k], r.segment.lat_deg[i]);
    ASSERT_EQ(r.drive.can_speed_mps[k], r.segment.can_speed_mps[i]);
    ASSERT_EQ(r.drive.gyro_down_radps[k], r.segment.gyro_down_radps[i]);
    ASSERT_EQ(r.drive.gap[k], r.segment.gap[k]);
  }
}

TEST(PublicApi, TheStreamingMonitorScoresEveryFixAsTheLibrarysMonitor) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const api::Drive& drive = real_drive().drive;
  api::MonitorOptions options;
  options.thresholds = api::monitor_thresholds_for_rate(options, 1.0, 10.0);
  api::StreamingMonitor ours(options);
  DriveMonitor library(api::to_library(options));
  double t_s = 0.0;
  std::size_t evaluated = 0;
  for (std::size_t i = 0; i < drive.fix_count(); ++i) {
    if (i > 0) t_s += drive.dt_s[i - 1];
    ours.push_speed(t_s, drive.can_speed_mps[i]);
    library.push_speed(t_s, drive.can_speed_mps[i]);
    ours.push_heading_rate(t_s, drive.gyro_down_radps[i]);
    library.push_heading_rate(t_s, drive.gyro_down_radps[i]);
    const api::MonitorScore score = ours.push_fix(t_s, drive.lat_deg[i], drive.lon_deg[i]);
    expect_same_score(score, library.push_fix(t_s, drive.lat_deg[i], drive.lon_deg[i]), i);
    EXPECT_TRUE(std::isfinite(score.score)) << "fix " << i;
    evaluated += score.evaluated;
  }
  EXPECT_GT(evaluated, drive.fix_count() / 2);
}

TEST(PublicApi, ScoringADriveGivesDetectsMonitorScores) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const RealDrive& r = real_drive();
  api::MonitorOptions options;
  options.thresholds = api::monitor_thresholds_for_rate(options, 1.0, 10.0);
  const std::vector<api::MonitorScore> ours = api::score_drive(r.drive, options);
  const std::vector<MonitorScore> library =
      run_monitor(make_detector_input(r.segment, r.segment.lat_deg, r.segment.lon_deg, Eigen::VectorXd()),
                  api::to_library(options), MotionOptions{});
  ASSERT_EQ(ours.size(), library.size());
  for (std::size_t i = 0; i < ours.size(); ++i) expect_same_score(ours[i], library[i], i);
}

TEST(PublicApi, ADriveOfUnequalSeriesIsRefusedNamingItsSource) {
  api::Drive drive;
  drive.source = "my-drive";
  drive.t_boot_s = drive.dt_s = drive.lat_deg = drive.lon_deg = drive.steering_deg = {0.0, 0.1, 0.2};
  drive.can_speed_mps = {10.0, 10.0};
  drive.gap = {0, 0, 0};
  try {
    api::score_drive(drive, api::MonitorOptions());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("my-drive"), std::string::npos) << error.what();
  }
}

TEST(PublicApi, ADetectFileReadsAsTheSchemaReaderReadsIt) {
  const testing::ScratchDir dir("public-api-detect");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  DetectResult result;
  DetectorRecord detector;
  detector.id = "monitor";
  detector.threshold = 1.0;
  detector.threshold_rule = "designed 1 per hour";
  detector.units = "1";
  detector.description = "consistency monitor";
  result.detectors = {detector};
  ScenarioRecord scenario;
  scenario.id = "0";
  scenario.name = "drift";
  scenario.source = "attacks.h5";
  scenario.predicted_step_m = scenario.gnss_step_m = Eigen::VectorXd::Constant(3, 1.0);
  scenario.detectors = {{(Eigen::VectorXd(3) << kNaN, 0.5, 2.0).finished(), {0, 0, 1}}};
  result.scenarios = {scenario};
  result.results.values =
      Eigen::MatrixXd::Constant(1, static_cast<Eigen::Index>(detect_result_columns().size()), 3.0);
  result.results.column_names = detect_result_columns();
  result.result_scenario = {"drift"};
  result.result_detector = {"monitor"};
  CleanFalseAlarms clean;
  clean.clean_hours = 0.5;
  clean.alarm_events = 1;
  clean.false_alarms_per_hour = 2.0;
  result.clean = {clean};
  result.roc = {std::nullopt};
  result.step_us_median = {1.0};
  write_detect_file(dir / "detect.h5", result, Provenance{});

  const api::DetectFile file = api::read_detect_file(dir / "detect.h5");
  ASSERT_EQ(file.detectors.size(), 1u);
  EXPECT_EQ(file.detectors[0].id, "monitor");
  EXPECT_EQ(file.detectors[0].threshold, 1.0);
  EXPECT_EQ(file.detectors[0].threshold_rule, "designed 1 per hour");
  ASSERT_EQ(file.scenarios.size(), 1u);
  EXPECT_EQ(file.scenarios[0].name, "drift");
  ASSERT_EQ(file.scenarios[0].detectors.size(), 1u);
  EXPECT_TRUE(std::isnan(file.scenarios[0].detectors[0].score[0]));
  EXPECT_EQ(file.scenarios[0].detectors[0].score[2], 2.0);
  EXPECT_EQ(file.scenarios[0].detectors[0].alarm, (std::vector<std::uint8_t>{0, 0, 1}));
  ASSERT_EQ(file.clean.size(), 1u);
  EXPECT_EQ(file.clean[0].alarm_events, 1);
  EXPECT_EQ(file.results.columns, detect_result_columns());
  ASSERT_EQ(file.results.rows.size(), 1u);
  EXPECT_EQ(file.results.rows[0][0], 3.0);
  EXPECT_EQ(file.results.detector, (std::vector<std::string>{"monitor"}));
}

TEST(PublicApi, AMissingDetectFileIsAnErrorNamingIt) {
  try {
    api::read_detect_file("/nonexistent/detect.h5");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/detect.h5"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace gnssguard
