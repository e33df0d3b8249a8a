// [detect.poisoning] and the car tail's limits as the manifest sets them, and which of a car's
// earlier drives the poisoning attacker spoofs.
#include "detection/evaluation/history_poisoning.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "attack/synthetic_drive.hpp"
#include "core/error.hpp"
#include "core/manifest.hpp"
#include "detection/evaluation/clean_drives.hpp"
#include "detection/registry/detect_options.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {
namespace {

const std::string kCarTail = "[detect]\nfalse_alarms_per_hour = 1.0\nthreshold_learning = \"car\"\n";

DetectOptions parsed(const std::string& text) {
  return DetectOptions::from_manifest(Manifest::parse(text, "m.toml").section("detect"));
}

/// The ConfigError's dataset for `text`, or "no error".
std::string error_key(const std::string& text) {
  try {
    parsed(text);
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.file(), "m.toml");
    return error.dataset();
  }
  return "no error";
}

TEST(HistoryPoisoning, TheTableIsReadWithItsKeys) {
  EXPECT_FALSE(parsed(kCarTail).evaluation.poisoning.enabled);
  const PoisoningOptions poisoning =
      parsed(kCarTail +
             "[detect.poisoning]\ndrift_rate_mps = [0.2, 0.4]\nfraction = 0.3\nseed = 4\nonset_s = 5.0\n")
          .evaluation.poisoning;
  EXPECT_TRUE(poisoning.enabled);
  EXPECT_EQ(poisoning.drift_min_mps, 0.2);
  EXPECT_EQ(poisoning.drift_max_mps, 0.4);
  EXPECT_EQ(poisoning.fraction, 0.3);
  EXPECT_EQ(poisoning.seed, 4u);
  EXPECT_EQ(poisoning.onset_s, 5.0);
  const PoisoningOptions one_rate =
      parsed(kCarTail + "[detect.poisoning]\ndrift_rate_mps = 0.3\n").evaluation.poisoning;
  EXPECT_EQ(one_rate.drift_min_mps, 0.3);
  EXPECT_EQ(one_rate.drift_max_mps, 0.3);
}

TEST(HistoryPoisoning, ABadValueNamesItsKey) {
  EXPECT_EQ(error_key(kCarTail + "[detect.poisoning]\nfraction = 2.0\n"),
            "detect.poisoning.fraction (line 5)");
  EXPECT_EQ(error_key(kCarTail + "[detect.poisoning]\ndrift_rate_mps = [0.5, 0.1]\n"),
            "detect.poisoning.drift_rate_mps (line 5)");
  EXPECT_EQ(error_key(kCarTail + "[detect.poisoning]\ndrift_rate_mps = -0.1\n"),
            "detect.poisoning.drift_rate_mps (line 5)");
  EXPECT_EQ(error_key(kCarTail + "[detect.poisoning]\nrate = 0.1\n").find("detect.poisoning.rate"), 0u);
  // Without the car tail there is no history to poison.
  EXPECT_EQ(error_key("[detect]\nfalse_alarms_per_hour = 1.0\n[detect.poisoning]\nfraction = 0.5\n"),
            "detect.poisoning (line 3)");
}

TEST(HistoryPoisoning, TheCarTailsLimitsAreReadAndChecked) {
  const DetectOptions defaults = parsed(kCarTail);
  EXPECT_EQ(defaults.thresholds.car_tail_max_factor, 2.0);
  EXPECT_EQ(defaults.thresholds.car_tail_max_step, 1.1);
  EXPECT_TRUE(defaults.thresholds.car_tail_vetting);
  const DetectOptions set =
      parsed(kCarTail + "car_tail_max_factor = 3.0\ncar_tail_max_step = 1.5\ncar_tail_vetting = false\n");
  EXPECT_EQ(set.thresholds.car_tail_max_factor, 3.0);
  EXPECT_EQ(set.thresholds.car_tail_max_step, 1.5);
  EXPECT_FALSE(set.thresholds.car_tail_vetting);
  EXPECT_EQ(error_key(kCarTail + "car_tail_max_factor = 0.5\n"), "detect.car_tail_max_factor (line 4)");
  EXPECT_EQ(error_key(kCarTail + "car_tail_max_step = 0.9\n"), "detect.car_tail_max_step (line 4)");
  EXPECT_EQ(error_key("[detect]\nfalse_alarms_per_hour = 1.0\ncar_tail_max_factor = 2.0\n"),
            "detect.car_tail_max_factor (line 3)");  // a limit of a car tail that is off
}

AlignedSegment segment_at(const std::string& source) {
  testing::DriveOptions options;
  options.duration_s = 20.0;
  options.dropped_epochs = {};
  AlignedSegment segment = testing::synthetic_drive(options);
  segment.source = source;
  return segment;
}

TEST(HistoryPoisoning, OnlyTheAttackedCarsEarlierDrivesArePoisoned) {
  std::vector<AlignedSegment> segments;
  for (const char* car : {"0000000000000001", "0000000000000003"}) {
    for (int number = 0; number < 10; ++number)
      segments.push_back(
          segment_at(std::string("/d/Chunk_1/") + car + "|2019-06-03--10-00-00/" + std::to_string(number)));
  }
  PoisoningOptions poisoning;
  poisoning.enabled = true;
  poisoning.fraction = 0.5;
  const std::vector<PoisonedSegment> poisoned = poisoned_segments(segments, {16, 18}, poisoning);
  ASSERT_EQ(poisoned.size(), 4u);  // half of the 7 segments 10-17 but 16
  for (const PoisonedSegment& p : poisoned) {
    EXPECT_GE(p.segment, 10u);
    EXPECT_LT(p.segment, 18u);
    EXPECT_NE(p.segment, 16u);
    EXPECT_GE(p.drift_rate_mps, 0.1);
    EXPECT_LE(p.drift_rate_mps, 0.5);
  }
  EXPECT_EQ(poisoned_segments(segments, {16, 18}, poisoning).front().segment, poisoned.front().segment);
  poisoning.onset_s = 30.0;  // past every 20 s segment's end
  EXPECT_TRUE(poisoned_segments(segments, {16, 18}, poisoning).empty());
}

TEST(HistoryPoisoning, APoisonedDriveDriftsAcrossTrackFromItsOnset) {
  CleanDrives drives;
  drives.segments = {segment_at("/d/Chunk_1/0000000000000003|2019-06-03--10-00-00/0")};
  drives.predicted = {Eigen::VectorXd::Zero(drives.segments[0].fix_count())};
  PoisoningOptions poisoning;
  poisoning.onset_s = 5.0;
  const DetectorInput input = poisoned_input(drives, {0, 0.4}, poisoning);
  const AlignedSegment& clean = drives.segments[0];
  const Eigen::Index before = 40, last = clean.fix_count() - 1;
  EXPECT_LT(haversine_distance_m(clean.lat_deg[before], clean.lon_deg[before], input.lat_deg[before],
                                 input.lon_deg[before]),
            1e-6);
  const double elapsed_s = clean.t_boot_s[last] - clean.t_boot_s[0] - poisoning.onset_s;
  EXPECT_NEAR(haversine_distance_m(clean.lat_deg[last], clean.lon_deg[last], input.lat_deg[last],
                                   input.lon_deg[last]),
              0.4 * elapsed_s, 0.3);
}

}  // namespace
}  // namespace gnssguard
