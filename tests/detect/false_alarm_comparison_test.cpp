// The no-attack control is clean driving: the ROC and the equal-false-alarm detection rates must
// not count it as an attack, and a zero-offset track is recognised as one.
#include "detection/evaluation/false_alarm_comparison.hpp"

#include <gtest/gtest.h>

#include "attack/synthetic_drive.hpp"
#include "io/route_file.hpp"  // LatLonDeg, which synthetic_drive.hpp uses
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

/// A run whose attacked fixes (the last 5 of 20) score `attacked_score`, the others `before_score`.
ScenarioRun run_with_scores(double before_score, double attacked_score, bool control) {
  ScenarioRun run;
  run.name = control ? "no_attack_control" : "attack";
  run.control = control;
  run.track.attacked.assign(20, 0);
  DetectorOutput output;
  output.score = Eigen::VectorXd::Constant(20, before_score);
  for (int i = 15; i < 20; ++i) {
    run.track.attacked[static_cast<std::size_t>(i)] = 1;
    output.score[i] = attacked_score;
  }
  run.outputs.push_back(output);
  return run;
}

CleanTestRun clean_test() {
  CleanTestRun test;
  test.scores.push_back({Eigen::VectorXd::LinSpaced(50, 0.0, 1.0), 3600.0});
  test.alarms.push_back(std::vector<std::uint8_t>(50, 0));
  test.speeds_mps.push_back(Eigen::VectorXd::Constant(50, 10.0));
  return test;
}

TEST(RocRecord, TheNoAttackControlIsNotCountedAsAnAttack) {
  // The attack peaks at 5, the control at 3, and a pre-onset score of 4 puts a threshold between them.
  const std::vector<ScenarioRun> runs = {run_with_scores(4.0, 5.0, false), run_with_scores(0.0, 3.0, true)};
  const RocRecord roc = roc_record(clean_test(), runs, 0, 40);
  for (Eigen::Index p = 0; p < roc.threshold.size(); ++p) {
    const double expected = roc.threshold[p] < 5.0 ? 1.0 : 0.0;  // the one attack, detected or not
    EXPECT_EQ(roc.detection_probability[p], expected) << "threshold " << roc.threshold[p];
  }
}

TEST(CleanFalseAlarms, RateComesWithItsExactPoissonUpperBound) {
  CleanTestRun test = clean_test();
  test.alarms.front()[3] = test.alarms.front()[4] = test.alarms.front()[10] = 1;  // 2 events in 1 h
  const CleanFalseAlarms clean = clean_false_alarms(test, 0.5);
  EXPECT_EQ(clean.alarm_events, 2);
  EXPECT_DOUBLE_EQ(clean.false_alarms_per_hour, 2.0);
  EXPECT_DOUBLE_EQ(clean.false_alarms_per_hour_upper95, poisson_rate_upper_bound(2, 1.0));
  EXPECT_NEAR(clean.false_alarms_per_hour_upper95, 6.296, 1e-3);  // chi2(0.95; 6) / 2
  // Its scores by speed: all 50 at 10 m/s, the largest (1) twice the threshold.
  const Eigen::Index town = 4;
  ASSERT_EQ(clean.by_speed.values(town, clean.by_speed.column_index("speed_low_mps")), 8.0);
  EXPECT_EQ(clean.by_speed.values(town, clean.by_speed.column_index("fixes")), 50.0);
  EXPECT_EQ(clean.by_speed.values(town, clean.by_speed.column_index("max_score_ratio")), 2.0);
}

TEST(NoAttackControl, AZeroOffsetTrackIsAControlAndAHalfMetreJumpIsNot) {
  const AlignedSegment drive = testing::synthetic_drive();
  SpoofedTrack track{drive.lat_deg, drive.lon_deg, drive.gnss_speed_mps,
                     std::vector<std::uint8_t>(static_cast<std::size_t>(drive.fix_count()), 0), 10};
  for (std::size_t i = 10; i < track.attacked.size(); ++i) track.attacked[i] = 1;
  EXPECT_TRUE(is_no_attack_control(track, drive));
  track.lat_deg[20] += 0.5 / 111320.0;  // half a metre north at one fix
  EXPECT_FALSE(is_no_attack_control(track, drive));
}

}  // namespace
}  // namespace gnssguard
