// The GNSS epoch as the receiver has it: measured per segment unless set, duplicate fixes merged, and
// a set epoch that makes every step a gap stopping align with the reason instead of an empty split.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "align/align.hpp"
#include "core/error.hpp"
#include "ingest/segment_reader.hpp"
#include "schema/ingest_file.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

/// A segment whose fixes are at utc_ms (fix i also at boot time i x 0.01 s past 1 s, latitude i),
/// with CAN/IMU spanning them all.
SegmentStreams segment_with_fixes_at(const std::vector<double>& utc_ms) {
  SegmentStreams streams;
  streams.source = "epoch-test";
  const auto count = static_cast<Eigen::Index>(utc_ms.size());
  streams.gnss_ublox.columns = gnss_ublox_columns();
  streams.gnss_ublox.t_boot_s.resize(count);
  streams.gnss_ublox.value = Eigen::MatrixXd::Zero(count, 6);
  for (Eigen::Index i = 0; i < count; ++i) {
    streams.gnss_ublox.t_boot_s[i] = 1.0 + 0.001 * utc_ms[static_cast<std::size_t>(i)];
    streams.gnss_ublox.value(i, kGnssLat) = static_cast<double>(i);
    streams.gnss_ublox.value(i, kGnssUtcMs) = 1.5e12 + utc_ms[static_cast<std::size_t>(i)];
  }
  const double end_s = 2.0 + 0.001 * utc_ms.back();
  auto stream = [&](std::vector<std::string> columns) {
    SensorStream s;
    s.t_boot_s = Eigen::VectorXd::LinSpaced(200, 0.0, end_s);
    s.value = Eigen::MatrixXd::Ones(200, static_cast<Eigen::Index>(columns.size()));
    s.columns = std::move(columns);
    return s;
  };
  streams.can_speed = stream({"speed_mps"});
  streams.can_steering = stream({"steering_deg"});
  streams.accelerometer = stream({"accel_forward_mps2", "accel_right_mps2", "accel_down_mps2"});
  return streams;
}

std::vector<double> steps_of(double step_ms, int count) {
  std::vector<double> utc_ms;
  for (int i = 0; i < count; ++i) utc_ms.push_back(step_ms * i);
  return utc_ms;
}

TEST(GnssEpoch, AFiveHertzSegmentIsMeasuredAt200MsAndHasNoGaps) {
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(segment_with_fixes_at(steps_of(200.0, 50)), {}, summary);
  EXPECT_EQ(summary.epoch_s, 0.2);
  EXPECT_EQ(summary.gaps, 0u);
  EXPECT_EQ(segment.fix_count(), 50);
}

TEST(GnssEpoch, ATwentyHertzSegmentMarksADroppedEpochOf100MsAsAGap) {
  std::vector<double> utc_ms = steps_of(50.0, 40);
  utc_ms.erase(utc_ms.begin() + 20);  // a dropped epoch: one 100 ms step
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(segment_with_fixes_at(utc_ms), {}, summary);
  EXPECT_EQ(summary.epoch_s, 0.05);
  EXPECT_EQ(summary.gaps, 1u);
  EXPECT_EQ(segment.gap[19], 1);
}

TEST(GnssEpoch, ASetNominalStepIsUsedInsteadOfTheMeasuredOne) {
  AlignOptions options;
  options.nominal_step_s = 0.1;
  AlignedSegmentSummary summary;
  align_segment(segment_with_fixes_at(steps_of(200.0, 20)), options, summary);
  EXPECT_EQ(summary.epoch_s, 0.1);
  EXPECT_EQ(summary.gaps, 19u);
}

TEST(GnssEpoch, TheMeasuredEpochLeavesDuplicateFixesOut) {
  // Every epoch reported twice, 1 ms apart: the raw steps' median is 50 ms, the receiver's epoch 100 ms.
  std::vector<double> utc_ms;
  for (int i = 0; i < 30; ++i) {
    utc_ms.push_back(100.0 * i);
    utc_ms.push_back(100.0 * i + 1.0);
  }
  EXPECT_EQ(measured_epoch_s(Eigen::Map<const Eigen::VectorXd>(utc_ms.data(), 60)), 0.1);
}

TEST(GnssEpoch, AFixOneMsAfterTheOneBeforeReplacesItAndIsNotAStep) {
  // The BMW drive's pattern: a fix 1 ms early, then the epoch's fix on the 100 ms grid.
  const std::vector<double> utc_ms = {0.0, 100.0, 199.0, 200.0, 300.0, 400.0};
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(segment_with_fixes_at(utc_ms), {}, summary);
  EXPECT_EQ(summary.epoch_s, 0.1);
  EXPECT_EQ(summary.fixes_in, 6u);
  ASSERT_EQ(segment.fix_count(), 5);
  EXPECT_EQ(segment.lat_deg[2], 3.0);  // the later fix kept
  for (Eigen::Index k = 0; k + 1 < segment.fix_count(); ++k) EXPECT_NEAR(segment.dt_s[k], 0.1, 1e-6);
  EXPECT_EQ(summary.gaps, 0u);
}

TEST(GnssEpoch, ASetNominalStepThatMakesEveryStepAGapSaysSoNamingTheFileAndKey) {
  const testing::ScratchDir dir("align-epoch-every-gap");
  const std::filesystem::path ingest = dir.path() / "ingest.h5";
  {
    IngestFileWriter writer(ingest);
    writer.write_segment(0, segment_with_fixes_at(steps_of(200.0, 30)));
    writer.finish(IngestSummary{1, 1, {}}, Provenance{});
  }
  AlignOptions options;
  options.nominal_step_s = 0.1;
  try {
    run_align(ingest, dir.path() / "align.h5", options, Provenance{});
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.file(), ingest.string());
    EXPECT_EQ(error.dataset(), "align.nominal_step_s");
    EXPECT_NE(error.reason().find("every step is 0.2 s (the median) against nominal_step_s 0.1 s"),
              std::string::npos)
        << error.reason();
    EXPECT_NE(error.reason().find("leave it out"), std::string::npos) << error.reason();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "align.h5"));
  // Left out, the epoch is measured and the same input aligns with no gap.
  run_align(ingest, dir.path() / "align.h5", AlignOptions{}, Provenance{});
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "align.h5"));
}

TEST(GnssEpoch, TheRealTenHertzSegmentIsMeasuredAtExactly100Ms) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const SegmentStreams streams = read_segment(testing::real_segment_dir());
  AlignedSegmentSummary summary;
  align_segment(streams, {}, summary);
  EXPECT_EQ(summary.epoch_s, 0.1);  // bit for bit the old fixed epoch, so the gaps are the same
  EXPECT_EQ(summary.gaps, 19u);
}

TEST(GnssEpoch, TheBmwDrivesFixOneMsAfterTheOneBeforeIsMerged) {
  const std::filesystem::path root = testing::bmw_data_root();
  const std::filesystem::path segment_dir =
      root / "comma2k19/bmw_m235i/a0b1c2d3e4f5a6b7|2018-04-08--10-31-37/4";
  if (!std::filesystem::is_directory(segment_dir))
    GTEST_SKIP() << "needs the BMW M235i drive (../shared/data/bmw-m235i or GNSSGUARD_BMW_DATA); not at "
                 << segment_dir;
  const SegmentStreams streams = read_segment(segment_dir);
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(streams, {}, summary);
  EXPECT_EQ(summary.epoch_s, 0.1);
  const std::size_t merged =
      summary.fixes_in - summary.fixes_dropped_outside_span - static_cast<std::size_t>(segment.fix_count());
  EXPECT_EQ(merged, 1u);
  EXPECT_GT(segment.dt_s.head(segment.fix_count() - 1).minCoeff(), 0.05);  // the 1 ms step is gone
}

}  // namespace
}  // namespace gnssguard
