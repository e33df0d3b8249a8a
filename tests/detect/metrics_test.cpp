// Tests of detection metrics on small hand-computed cases.
#include "detection/evaluation/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "detection/signals/detector_io.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {
namespace {

TEST(Metrics, AlarmRunsCountOncePerEvent) {
  const std::vector<std::uint8_t> alarm = {1, 1, 0, 1, 0, 0, 1, 1, 1};
  EXPECT_EQ(alarm_event_count(alarm, 0, alarm.size()), 3u);
  EXPECT_EQ(alarm_event_count(alarm, 1, 4), 2u);  // a run cut by the window start counts
  EXPECT_DOUBLE_EQ(false_alarms_per_hour({alarm, {0, 1, 0}}, {1800.0, 1800.0}), 4.0);
}

TEST(Metrics, ScoreAttackMatchesHandComputedCase) {
  // 10 fixes at 0.1 s; the fake moves 1 m further east per fix from fix 4 on.
  const Eigen::Index n = 10;
  Eigen::VectorXd t(n), lat = Eigen::VectorXd::Constant(n, 37.0), lon = Eigen::VectorXd::Constant(n, -122.0);
  SpoofedTrack fake{lat, lon, Eigen::VectorXd::Zero(n), std::vector<std::uint8_t>(n, 0), 4};
  for (Eigen::Index i = 0; i < n; ++i) {
    t[i] = 100.0 + 0.1 * static_cast<double>(i);
    if (i >= 4) {
      fake.attacked[i] = 1;
      fake.lon_deg[i] = destination_point(37.0, -122.0, 90.0, static_cast<double>(i - 3)).lon_deg;
    }
  }
  const std::vector<std::uint8_t> alarm = {0, 1, 1, 0, 0, 0, 0, 1, 1, 0};
  const AttackDetection d = score_attack(t, lat, lon, fake, alarm);
  EXPECT_TRUE(d.detected);
  EXPECT_EQ(d.first_detection_fix, 7);
  EXPECT_NEAR(d.time_to_detect_s, 0.3, 1e-12);
  EXPECT_NEAR(d.offset_at_detection_m, 4.0, 1e-6);
  EXPECT_NEAR(d.max_undetected_offset_m, 3.0, 1e-6);
  EXPECT_EQ(d.false_alarms_before_onset, 1u);

  const AttackDetection missed = score_attack(t, lat, lon, fake, std::vector<std::uint8_t>(n, 0));
  EXPECT_FALSE(missed.detected);
  EXPECT_TRUE(std::isnan(missed.time_to_detect_s));
  EXPECT_NEAR(missed.max_undetected_offset_m, 6.0, 1e-6);
}

TEST(Metrics, RocOfHandComputedScoresAndItsArea) {
  Eigen::VectorXd clean(4);
  clean << 0.1, 0.2, 0.3, 0.4;
  Eigen::VectorXd strong(3), weak(3);
  strong << 0.0, 0.9, 0.1;
  weak << 0.0, 0.25, 0.1;
  const std::vector<CleanScores> clean_drives{{clean, 3600.0}};
  const std::vector<AttackScores> attacks{{strong, {0, 1, 1}}, {weak, {0, 1, 1}}};
  const RocCurve roc = roc_curve(clean_drives, attacks, {0.05, 0.22, 0.5, 1.0});
  ASSERT_EQ(roc.points.size(), 4u);
  EXPECT_DOUBLE_EQ(roc.points[0].false_alarm_rate, 1.0);
  EXPECT_DOUBLE_EQ(roc.points[0].false_alarms_per_hour, 1.0);  // one run of 4 alarms
  EXPECT_DOUBLE_EQ(roc.points[1].false_alarm_rate, 0.5);
  EXPECT_DOUBLE_EQ(roc.points[1].detection_probability, 1.0);
  EXPECT_DOUBLE_EQ(roc.points[2].false_alarm_rate, 0.0);
  EXPECT_DOUBLE_EQ(roc.points[2].detection_probability, 0.5);
  EXPECT_DOUBLE_EQ(roc.points[3].detection_probability, 0.0);
  // Points (0,0) (0,0.5) (0.5,1) (1,1): area 0.5 * (0.5 + 1) * 0.5 + 0.5 = 0.875
  EXPECT_NEAR(roc.auc, 0.875, 1e-12);
}

TEST(Metrics, RocThresholdsSpanFromEverythingToNothingAlarming) {
  Eigen::VectorXd clean(3), attack(2);
  clean << 0.1, 0.2, NAN;
  attack << 0.5, 0.3;
  const std::vector<CleanScores> c{{clean, 10.0}};
  const std::vector<AttackScores> a{{attack, {1, 1}}};
  const std::vector<double> thresholds = roc_thresholds(c, a, 4);
  ASSERT_GE(thresholds.size(), 2u);
  EXPECT_LT(thresholds.front(), 0.1);
  EXPECT_DOUBLE_EQ(thresholds.back(), 0.5);
  const RocCurve roc = roc_curve(c, a, thresholds);
  EXPECT_DOUBLE_EQ(roc.points.front().false_alarm_rate, 1.0);
  EXPECT_DOUBLE_EQ(roc.points.back().detection_probability, 0.0);
  EXPECT_DOUBLE_EQ(roc.auc, 1.0);  // every attack score is above every clean score
}

// Hand-computed: one clean hour, scores 5 . 3 . 4 4 with NaN gaps between the runs.
TEST(Metrics, EqualFalseAlarmThresholdMeetsTheBudgetFromBelow) {
  Eigen::VectorXd score(7);
  score << 5.0, NAN, 3.0, NAN, 4.0, 4.0, 1.0;
  const std::vector<CleanScores> clean{{score, 3600.0}};
  const FalseAlarmOperatingPoint none = threshold_for_false_alarm_rate(clean, 0.0);
  EXPECT_DOUBLE_EQ(none.threshold, 5.0);  // the largest clean score: nothing above it
  EXPECT_EQ(none.alarm_events, 0u);
  const FalseAlarmOperatingPoint one = threshold_for_false_alarm_rate(clean, 1.0);
  EXPECT_DOUBLE_EQ(one.threshold, 4.0);  // 5 alarms alone; below 4 the run 4 4 adds a second event
  EXPECT_EQ(one.alarm_events, 1u);
  EXPECT_DOUBLE_EQ(one.false_alarms_per_hour, 1.0);
  const FalseAlarmOperatingPoint two =
      threshold_for_false_alarm_rate(clean, 2.5);  // budgets between steps round down
  EXPECT_DOUBLE_EQ(two.threshold, 3.0);
  EXPECT_EQ(two.alarm_events, 2u);
  const FalseAlarmOperatingPoint all = threshold_for_false_alarm_rate(clean, 100.0);
  EXPECT_LT(all.threshold, 1.0);  // everything alarms: 5 | 3 | 4 4 1 are three events
  EXPECT_EQ(all.alarm_events, 3u);
  EXPECT_THROW(threshold_for_false_alarm_rate(clean, -1.0), DataError);
  EXPECT_THROW(threshold_for_false_alarm_rate({{score, 0.0}}, 1.0), DataError);
}

// Events are not monotone in the threshold (lowering it can merge two runs into one); the point must
// hold the budget at every higher threshold, checked here against counting alarms directly.
TEST(Metrics, EqualFalseAlarmThresholdAgreesWithCountingEventsAtEveryThreshold) {
  std::mt19937_64 engine(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<CleanScores> clean;
  for (int drive = 0; drive < 3; ++drive) {
    Eigen::VectorXd score(200);
    for (Eigen::Index i = 0; i < score.size(); ++i)
      score[i] = i % 17 == 5 ? NAN : std::round(uniform(engine) * 50.0) / 10.0;
    clean.push_back({score, 600.0});
  }
  auto events_per_hour = [&](double threshold) {
    std::vector<std::vector<std::uint8_t>> alarms;
    std::vector<double> durations;
    for (const CleanScores& drive : clean) {
      alarms.push_back(alarms_above(drive.score, threshold));
      durations.push_back(drive.duration_s);
    }
    return false_alarms_per_hour(alarms, durations);
  };
  for (double target : {0.0, 2.0, 20.0, 100.0, 400.0}) {
    const FalseAlarmOperatingPoint point = threshold_for_false_alarm_rate(clean, target);
    EXPECT_DOUBLE_EQ(point.false_alarms_per_hour, events_per_hour(point.threshold)) << target;
    EXPECT_LE(point.false_alarms_per_hour, target) << target;
    for (double above = point.threshold; above <= 5.0; above += 0.05)
      EXPECT_LE(events_per_hour(above), target) << target;
    // Letting the fixes at the threshold alarm too breaks the budget (unless everything already alarms).
    bool a_score_at_threshold = false;
    for (const CleanScores& drive : clean)
      a_score_at_threshold = a_score_at_threshold || (drive.score.array() == point.threshold).any();
    if (a_score_at_threshold) {
      EXPECT_GT(events_per_hour(std::nextafter(point.threshold, -INFINITY)), target) << target;
    }
  }
}

}  // namespace
}  // namespace gnssguard
