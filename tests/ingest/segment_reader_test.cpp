// Reading the real comma2k19 segment, finding segments at every level of the tree, and rejecting
// corrupted copies with one clear reason.
#include "ingest/segment_reader.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "io/npy.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

std::string data_error_text(const fs::path& segment) {
  try {
    read_segment(segment);
  } catch (const DataError& error) {
    return error.what();
  }
  return "no error";
}

TEST(ReadSegment, RealSegmentHasItsKnownShape) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const SegmentStreams streams = read_segment(testing::real_segment_dir());
  EXPECT_EQ(streams.gnss_ublox.size(), 579);
  EXPECT_EQ(streams.gnss_ublox.value.cols(), 6);
  EXPECT_EQ(streams.can_speed.size(), 4974);
  EXPECT_EQ(streams.accelerometer.size(), 6256);
  ASSERT_TRUE(streams.gyro.has_value());
  ASSERT_TRUE(streams.wheel_speed.has_value());
  ASSERT_TRUE(streams.global_pose.has_value());
  EXPECT_EQ(streams.global_pose->t_boot_s.size(), 1200);
}

TEST(FindSegments, FindsTheSegmentFromRootChunkRouteAndSegment) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const fs::path segment = testing::real_segment_dir();
  for (const fs::path& start :
       {testing::real_data_root(), testing::real_data_root() / "Example_1", segment.parent_path(), segment}) {
    const auto found = find_segments(start);
    ASSERT_EQ(found.size(), 1u) << start;
    EXPECT_EQ(fs::canonical(found[0]), fs::canonical(segment));
  }
}

TEST(FindSegments, OrdersSegmentNumbersAsIntegers) {
  testing::ScratchDir dir("ingest");
  for (const char* number : {"10", "2", "1"})
    fs::create_directories(dir / "route" / number / "processed_log/GNSS/live_gnss_ublox");
  const auto found = find_segments(dir.path());
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].filename(), "1");
  EXPECT_EQ(found[1].filename(), "2");
  EXPECT_EQ(found[2].filename(), "10");
}

TEST(ReadSegment, RouteFolderRenamedWithUnderscoreStillReads) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  testing::ScratchDir dir("ingest");
  const fs::path segment = dir / "Chunk_1/b0c9d2329ad1606b_2018-08-02--08-34-47/40";
  testing::copy_real_segment(segment);
  ASSERT_EQ(find_segments(dir.path()).size(), 1u);
  EXPECT_EQ(read_segment(segment).gnss_ublox.size(), 579);
}

TEST(ReadSegment, MissingOptionalStreamsAreAllowed) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  testing::ScratchDir dir("ingest");
  const fs::path segment = dir / "seg with spaces/0";
  testing::copy_real_segment(segment);
  fs::remove_all(segment / "processed_log/IMU/gyro");
  fs::remove_all(segment / "processed_log/CAN/wheel_speed");
  fs::remove_all(segment / "global_pose");
  const SegmentStreams streams = read_segment(segment);
  EXPECT_FALSE(streams.gyro.has_value());
  EXPECT_FALSE(streams.wheel_speed.has_value());
  EXPECT_FALSE(streams.global_pose.has_value());
}

class CorruptedSegment : public ::testing::Test {
 protected:
  CorruptedSegment() : dir_("ingest"), segment_(dir_ / "route/0") {}
  void SetUp() override {
    GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
    testing::copy_real_segment(segment_);
  }
  fs::path stream(const std::string& name) const { return segment_ / "processed_log" / name; }
  testing::ScratchDir dir_;
  fs::path segment_;
};

TEST_F(CorruptedSegment, TruncatedValueNamesTheFile) {
  const fs::path value = stream("GNSS/live_gnss_ublox/value");
  fs::resize_file(value, fs::file_size(value) - 100);
  const std::string text = data_error_text(segment_);
  EXPECT_EQ(text.rfind(value.string() + ": truncated data", 0), 0u) << text;
}

TEST_F(CorruptedSegment, NaNLatitudeNamesRowAndColumn) {
  const fs::path value = stream("GNSS/live_gnss_ublox/value");
  NpyArray gnss = read_npy(value);
  gnss.values[10 * 6 + 0] = std::nan("");
  write_npy(value, gnss);
  EXPECT_EQ(data_error_text(segment_), value.string() + ": non-finite value nan at row 10, column 0");
}

TEST_F(CorruptedSegment, DecreasingTimeNamesTheRow) {
  const fs::path t = stream("CAN/speed/t");
  NpyArray times = read_npy(t);
  std::swap(times.values[100], times.values[101]);
  write_npy(t, times);
  const std::string text = data_error_text(segment_);
  EXPECT_EQ(text.rfind(t.string() + ": time not strictly increasing: row 101", 0), 0u) << text;
}

TEST_F(CorruptedSegment, MissingRequiredStreamNamesTheFolder) {
  fs::remove_all(stream("CAN/steering_angle"));
  EXPECT_EQ(data_error_text(segment_), stream("CAN/steering_angle").string() + ": missing stream folder");
}

TEST_F(CorruptedSegment, LengthMismatchBetweenTimeAndValue) {
  const fs::path t = stream("IMU/accelerometer/t");
  NpyArray times = read_npy(t);
  times.values.pop_back();
  times.shape = {times.values.size()};
  write_npy(t, times);
  const std::string text = data_error_text(segment_);
  EXPECT_NE(text.find("6256 rows but"), std::string::npos) << text;
}

TEST_F(CorruptedSegment, EmptyStreamIsRejected) {
  write_npy(stream("CAN/speed/t"), make_npy_float64({}, {0}));
  write_npy(stream("CAN/speed/value"), make_npy_float64({}, {0, 1}));
  EXPECT_EQ(data_error_text(segment_), stream("CAN/speed/value").string() + ": empty stream");
}

TEST_F(CorruptedSegment, LatitudeOutOfRangeIsRejected) {
  const fs::path value = stream("GNSS/live_gnss_ublox/value");
  NpyArray gnss = read_npy(value);
  gnss.values[3 * 6 + 0] = 123.0;
  write_npy(value, gnss);
  EXPECT_EQ(data_error_text(segment_).rfind(value.string() + ": latitude/longitude out of range at row 3", 0),
            0u);
}

}  // namespace
}  // namespace gnssguard
