// The public API's score_drive_with: every registry detector scores one drive at a designed rate,
// the monitor's row is the monitor with its thresholds designed at the drive's fix rate, and what
// one drive cannot support is refused in one line naming the setting.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "gnssguard/gnssguard.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

const api::Drive& real_drive() {
  static const api::Drive drive = api::read_segment_drive(testing::real_segment_dir());
  return drive;
}

// What the step detectors compare the GNSS step with: dead reckoning, speed x dt.
api::DetectorScoringOptions with_predicted_step(const api::Drive& drive) {
  api::DetectorScoringOptions options;
  for (std::size_t i = 0; i < drive.fix_count(); ++i)
    options.predicted_step_m.push_back(drive.can_speed_mps[i] * drive.dt_s[i]);
  return options;
}

std::string message_of(const api::Drive& drive, const std::string& detector,
                       const api::DetectorScoringOptions& options) {
  try {
    api::score_drive_with(drive, detector, options);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(ScoreDetector, EveryRegistryDetectorScoresMostOfTheRealSegmentAndAlarmsAboveItsThreshold) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const api::Drive& drive = real_drive();
  for (const std::string& detector : api::detector_names()) {
    api::DetectorScoringOptions options = with_predicted_step(drive);
    if (detector == "cusum") options.threshold = 5.0, options.cusum_drift = 2.0;
    const api::DetectorScores scores = api::score_drive_with(drive, detector, options);
    ASSERT_EQ(scores.score.size(), drive.fix_count()) << detector;
    ASSERT_EQ(scores.alarm.size(), drive.fix_count()) << detector;
    EXPECT_TRUE(std::isfinite(scores.threshold) && scores.threshold > 0.0) << detector;
    std::size_t finite = 0;
    for (std::size_t i = 0; i < drive.fix_count(); ++i) {
      finite += std::isfinite(scores.score[i]);
      EXPECT_EQ(scores.alarm[i], scores.score[i] > scores.threshold) << detector << " fix " << i;
      if (i < scores.first_scored_fix) {
        EXPECT_TRUE(std::isnan(scores.score[i])) << detector << " fix " << i;
      }
    }
    EXPECT_GT(finite, drive.fix_count() / 2) << detector;
  }
}

TEST(ScoreDetector, TheMonitorsRowIsTheMonitorWithThresholdsDesignedAtTheDrivesFixRate) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const api::Drive& drive = real_drive();
  double seconds = 0.0, steps = 0.0;
  for (std::size_t i = 0; i + 1 < drive.fix_count(); ++i) {
    if (std::isfinite(drive.dt_s[i])) seconds += drive.dt_s[i], ++steps;
  }
  api::MonitorOptions options;
  options.thresholds = api::monitor_thresholds_for_rate(options, 0.5, steps / seconds);
  const std::vector<api::MonitorScore> expected = api::score_drive(drive, options);
  api::DetectorScoringOptions scoring;
  scoring.false_alarms_per_hour = 0.5;
  const api::DetectorScores scores = api::score_drive_with(drive, "monitor", scoring);
  EXPECT_EQ(scores.threshold, 1.0);
  for (std::size_t i = 0; i < drive.fix_count(); ++i) {
    if (expected[i].evaluated) {
      EXPECT_EQ(scores.score[i], expected[i].score) << "fix " << i;
    } else {
      EXPECT_TRUE(std::isnan(scores.score[i])) << "fix " << i;
    }
  }
}

TEST(ScoreDetector, ALowerDesignedRateGivesAHigherThreshold) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  for (const std::string detector : {"calibrated", "displacement", "heading"}) {
    api::DetectorScoringOptions rare = with_predicted_step(real_drive()), often = rare;
    rare.false_alarms_per_hour = 0.1;
    often.false_alarms_per_hour = 10.0;
    EXPECT_GT(api::score_drive_with(real_drive(), detector, rare).threshold,
              api::score_drive_with(real_drive(), detector, often).threshold)
        << detector;
  }
}

TEST(ScoreDetector, RefusesWhatOneDriveCannotSupportInOneLineNamingTheSetting) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const api::Drive& drive = real_drive();
  EXPECT_EQ(
      message_of(drive, "nope", {}).rfind("detector: 'nope' is not a detector of the registry (paper", 0),
      0u);
  api::DetectorScoringOptions zero_rate;
  zero_rate.false_alarms_per_hour = 0.0;
  EXPECT_EQ(message_of(drive, "heading", zero_rate),
            "false_alarms_per_hour: must be a finite rate > 0 per hour, got 0");
  EXPECT_NE(message_of(drive, "paper", {}).find("predicted_step_m: detector 'paper' scores the GNSS step"),
            std::string::npos);
  EXPECT_NE(message_of(drive, "cusum", with_predicted_step(drive)).find("give its threshold and cusum_drift"),
            std::string::npos);
}

}  // namespace
}  // namespace gnssguard
