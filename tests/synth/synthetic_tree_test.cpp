// The synthetic tree has the real comma2k19 segment's layout, dtypes and shapes, and is reproducible.
#include "synth/synthetic_tree.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <map>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/npy.hpp"
#include "support/test_support.hpp"

namespace gnssguard::synth {
namespace {

namespace fs = std::filesystem;

const fs::path kRealSegment = gnssguard::testing::real_segment_dir();

const std::vector<std::string> kFiles = {"processed_log/GNSS/live_gnss_ublox/t",
                                         "processed_log/GNSS/live_gnss_ublox/value",
                                         "processed_log/CAN/speed/t",
                                         "processed_log/CAN/speed/value",
                                         "processed_log/CAN/steering_angle/t",
                                         "processed_log/CAN/steering_angle/value",
                                         "processed_log/CAN/wheel_speed/t",
                                         "processed_log/CAN/wheel_speed/value",
                                         "processed_log/IMU/accelerometer/t",
                                         "processed_log/IMU/accelerometer/value",
                                         "processed_log/IMU/gyro/t",
                                         "processed_log/IMU/gyro/value",
                                         "global_pose/frame_times",
                                         "global_pose/frame_gps_times",
                                         "global_pose/frame_positions",
                                         "global_pose/frame_velocities",
                                         "global_pose/frame_orientations"};

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("gnssguard_synth_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  return dir;
}

SynthOptions small_options(const fs::path& out, std::uint64_t seed) {
  SynthOptions options;
  options.output_dir = out;
  options.segments = 3;
  options.segments_per_route = 2;
  options.duration_s = 20.0;
  options.seed = seed;
  return options;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every regular file under root, relative path -> bytes.
std::map<std::string, std::string> tree_bytes(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).string()] = file_bytes(entry.path());
  }
  return files;
}

TEST(SyntheticTree, HasComma2k19LayoutWithRoutesOfConsecutiveSegments) {
  const fs::path out = temp_dir("layout");
  const SynthSummary summary = write_synthetic_tree(small_options(out, 5));
  ASSERT_EQ(summary.segment_dirs.size(), 3u);
  EXPECT_EQ(summary.segment_dirs[0].parent_path(), summary.segment_dirs[1].parent_path());
  EXPECT_NE(summary.segment_dirs[1].parent_path(), summary.segment_dirs[2].parent_path());
  EXPECT_EQ(summary.segment_dirs[0].filename(), "0");
  EXPECT_EQ(summary.segment_dirs[1].filename(), "1");
  EXPECT_EQ(summary.segment_dirs[0].parent_path().parent_path(), out / "Chunk_1");
  const std::string route = summary.segment_dirs[0].parent_path().filename().string();
  EXPECT_EQ(route.size(), 16u + 1u + 20u) << route;
  EXPECT_EQ(route[16], '|');
  EXPECT_FALSE(fs::exists(partial_output_path(out)));
  for (const auto& file : kFiles) EXPECT_TRUE(fs::is_regular_file(summary.segment_dirs[0] / file)) << file;
}

TEST(SyntheticTree, EveryFileHasTheRealSegmentsDtypeAndShapePattern) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const fs::path out = temp_dir("shapes");
  const SynthSummary summary = write_synthetic_tree(small_options(out, 5));
  for (const auto& file : kFiles) {
    const NpyArray real = read_npy(kRealSegment / file);
    const NpyArray synthetic = read_npy(summary.segment_dirs[1] / file);
    EXPECT_EQ(synthetic.dtype, real.dtype) << file;
    ASSERT_EQ(synthetic.shape.size(), real.shape.size()) << file;
    if (real.shape.size() == 2) {
      EXPECT_EQ(synthetic.shape[1], real.shape[1]) << file;
    }
    EXPECT_GT(synthetic.rows(), 10u) << file;
  }
}

TEST(SyntheticTree, ConsecutiveSegmentsContinueOneClockAndTrajectory) {
  const fs::path out = temp_dir("continuity");
  const SynthSummary summary = write_synthetic_tree(small_options(out, 5));
  const NpyArray t0 = read_npy(summary.segment_dirs[0] / "processed_log/CAN/speed/t");
  const NpyArray t1 = read_npy(summary.segment_dirs[1] / "processed_log/CAN/speed/t");
  const double gap_s = t1.values.front() - t0.values.back();
  EXPECT_GT(gap_s, 0.0);
  EXPECT_LT(gap_s, 0.03);
  const NpyArray g0 = read_npy(summary.segment_dirs[0] / "processed_log/GNSS/live_gnss_ublox/value");
  const NpyArray g1 = read_npy(summary.segment_dirs[1] / "processed_log/GNSS/live_gnss_ublox/value");
  const double utc_gap_ms = g1.at(0, 3) - g0.at(g0.rows() - 1, 3);
  EXPECT_TRUE(utc_gap_ms == 100.0 || utc_gap_ms == 200.0) << utc_gap_ms;
  EXPECT_NEAR(g1.at(0, 0), g0.at(g0.rows() - 1, 0), 1e-4);  // about 10 m of latitude
}

TEST(SyntheticTree, SameSeedGivesByteIdenticalFilesAndAnotherSeedDiffers) {
  const fs::path a = temp_dir("seed_a"), b = temp_dir("seed_b"), c = temp_dir("seed_c");
  write_synthetic_tree(small_options(a, 11));
  write_synthetic_tree(small_options(b, 11));
  write_synthetic_tree(small_options(c, 12));
  const auto bytes_a = tree_bytes(a), bytes_b = tree_bytes(b), bytes_c = tree_bytes(c);
  EXPECT_EQ(bytes_a.size(), kFiles.size() * 3);
  EXPECT_TRUE(bytes_a == bytes_b);
  EXPECT_NE(bytes_a.begin()->first, bytes_c.begin()->first);  // another dongle and start time
  ASSERT_EQ(bytes_c.size(), bytes_a.size());
  // Same file of the same segment (the nth in sorted order), different content.
  std::size_t differing = 0;
  for (auto ia = bytes_a.begin(), ic = bytes_c.begin(); ia != bytes_a.end(); ++ia, ++ic) {
    EXPECT_EQ(fs::path(ia->first).filename(), fs::path(ic->first).filename());
    differing += ia->second != ic->second ? 1 : 0;
  }
  EXPECT_EQ(differing, bytes_a.size());
}

TEST(SyntheticTree, RefusesToReplaceAnExistingFolderUnlessAsked) {
  const fs::path out = temp_dir("exists");
  fs::create_directories(out);
  try {
    write_synthetic_tree(small_options(out, 1));
    FAIL() << "expected DataError";
  } catch (const DataError& error) {
    EXPECT_NE(std::string(error.what()).find("output folder exists"), std::string::npos) << error.what();
  }
  SynthOptions options = small_options(out, 1);
  options.overwrite = true;
  EXPECT_EQ(write_synthetic_tree(options).segment_dirs.size(), 3u);
}

TEST(SyntheticTree, ReportsProgressPerSegment) {
  SynthOptions options = small_options(temp_dir("progress"), 3);
  std::vector<std::pair<int, int>> calls;
  options.progress = [&](int done, int total) { calls.emplace_back(done, total); };
  write_synthetic_tree(options);
  ASSERT_EQ(calls.size(), 3u);
  EXPECT_EQ(calls.back(), std::make_pair(3, 3));
}

}  // namespace
}  // namespace gnssguard::synth
