// Tests of the many-onset summary on hand-made detections: caught before the offset criterion
// counted right, intervals attached, conditions split, and the smallest drift rate found.
#include "detection/evaluation/onset_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "stats/proportion_interval.hpp"

namespace gnssguard {
namespace {

ScenarioRun drawn_run(const std::string& base, std::int64_t draw, const std::string& condition, bool detected,
                      double offset_m, double rate_mps = NAN, double undetected_offset_m = NAN) {
  ScenarioRun run;
  run.name = base + "#" + std::to_string(draw);
  run.drawn = OnsetDrawInfo{base, draw, condition, rate_mps};
  AttackDetection detection;
  detection.detected = detected;
  if (detected) {
    detection.offset_at_detection_m = offset_m;
    // A drift: the largest offset before the alarm is about the one at it.
    detection.max_undetected_offset_m = std::isnan(undetected_offset_m) ? offset_m : undetected_offset_m;
    detection.time_to_detect_s = offset_m;  // a 1 m/s drift: the time is the offset
  }
  run.detections = {detection};
  return run;
}

double value(const OnsetSummaryRecord& record, const std::string& attack, const std::string& condition,
             const std::string& column) {
  for (Eigen::Index r = 0; r < record.table.values.rows(); ++r) {
    if (record.attack[r] == attack && record.condition[r] == condition)
      return record.table.values(r, record.table.column_index(column));
  }
  return NAN;
}

TEST(OnsetSummary, CountsCaughtBeforeTheOffsetOnlyForAlarmsBeforeTheFakeWasThatFarOff) {
  const std::vector<ScenarioRun> runs = {
      drawn_run("jump", 0, "straight", true, 1.0), drawn_run("jump", 1, "straight", true, 5.0),
      // a replay 13 m off at its first fix, caught there: nothing was undetected
      drawn_run("replay", 0, "straight", true, 13.0, NAN, 0.0),
      drawn_run("replay", 1, "straight", true, 13.0, NAN, 13.0), drawn_run("jump", 2, "turning", false, 0.0),
      drawn_run("jump", 3, "turning", true, 3.4),
      drawn_run("jump", 4, "standing", true, 3.5),  // at 3.5 m: not before it
  };
  ScenarioRun single;  // a scenario of one onset is left out
  single.name = "freeze";
  single.detections = {AttackDetection{}};
  std::vector<ScenarioRun> with_single = runs;
  with_single.push_back(single);
  const auto record = summarise_onsets(with_single, {"cusum"}, {"a|r/0"}, 3.5);
  ASSERT_TRUE(record);
  EXPECT_TRUE(std::isnan(value(*record, "freeze", "all", "onsets")));
  EXPECT_DOUBLE_EQ(value(*record, "jump", "all", "onsets"), 5.0);
  EXPECT_DOUBLE_EQ(value(*record, "jump", "all", "detected"), 4.0);
  EXPECT_DOUBLE_EQ(value(*record, "jump", "all", "caught_early"), 2.0);
  const ProportionInterval early = proportion_interval(2, 5);
  EXPECT_DOUBLE_EQ(value(*record, "jump", "all", "caught_early_lower95"), early.lower);
  EXPECT_DOUBLE_EQ(value(*record, "jump", "all", "caught_early_upper95"), early.upper);
  EXPECT_DOUBLE_EQ(value(*record, "jump", "all", "offset_at_detection_median_m"), 0.5 * (3.4 + 3.5));
  EXPECT_DOUBLE_EQ(value(*record, "jump", "turning", "onsets"), 2.0);
  EXPECT_DOUBLE_EQ(value(*record, "jump", "turning", "caught_early"), 1.0);
  EXPECT_DOUBLE_EQ(value(*record, "jump", "standing", "caught_early"), 0.0);
  EXPECT_DOUBLE_EQ(value(*record, "replay", "all", "caught_early"), 1.0);
}

TEST(OnsetSummary, WithoutDrawnRunsThereIsNoRecord) {
  ScenarioRun single;
  single.detections = {AttackDetection{}};
  EXPECT_FALSE(summarise_onsets({single}, {"cusum"}, {"a|r/0"}, 3.5));
}

TEST(OnsetSummary, SmallestDriftRateIsTheFirstListedRateCaughtHalfTheTime) {
  std::vector<ScenarioRun> runs;
  // 0.1 m/s: 1 of 4 caught early; 0.5 m/s: 2 of 4 (the estimate reaches 0.5); 1.0: 4 of 4, whose lower
  // bound (0.025^(1/4) = 0.40) still does not.
  const std::vector<std::pair<double, int>> ladder = {{0.1, 1}, {0.5, 2}, {1.0, 4}};
  for (const auto& [rate, caught] : ladder) {
    const std::string base = "drift@rate_mps=" + std::to_string(rate);
    for (int k = 0; k < 4; ++k) {
      ScenarioRun run = drawn_run(base, k, "straight", true, k < caught ? 1.0 : 6.0, rate);
      run.segment = 0;
      runs.push_back(run);
    }
  }
  const auto record = summarise_onsets(runs, {"cusum"}, {"/data/Chunk_1/0000000000000003|2018-01-01/4"}, 3.5);
  ASSERT_TRUE(record);
  ASSERT_EQ(record->smallest_drift_rate.values.rows(), 1);
  EXPECT_EQ(record->drift_rate_car[0], "0000000000000003");
  EXPECT_DOUBLE_EQ(record->smallest_drift_rate.column("rate_point_mps")[0], 0.5);
  EXPECT_DOUBLE_EQ(record->smallest_drift_rate.column("caught_early_probability")[0], 0.5);
  EXPECT_TRUE(std::isnan(record->smallest_drift_rate.column("rate_lower95_mps")[0]));
  EXPECT_DOUBLE_EQ(record->smallest_drift_rate.column("rates_tried")[0], 3.0);
}

}  // namespace
}  // namespace gnssguard
