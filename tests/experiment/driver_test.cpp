// The driver end to end on the real segment: ingest -> align -> label from a manifest, skipping
// up-to-date stages on a re-run, bit-identical datasets across fresh runs, and bad inputs that end
// in one line, a non-zero exit and no output file.
#include <gtest/gtest.h>

#include <fstream>

#include "io/hdf5_reader.hpp"
#include "io/npy.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

fs::path write_manifest(const testing::ScratchDir& dir, const std::string& extra = "") {
  const fs::path path = dir / "foundation.toml";
  std::ofstream(path)
      << "[experiment]\nname = \"foundation\"\nstages = [\"ingest\", \"align\", \"label\"]\n\n"
         "[label]\nsplit = \"fractions\"\n"
      << extra;
  return path;
}

testing::CommandResult run(const fs::path& manifest, const fs::path& runs, const fs::path& data_root) {
  return testing::run_tool(
      "gnssguard", {"run", manifest.string(), "--out", runs.string(), "--data-root", data_root.string()});
}

TEST(Driver, RunsIngestAlignLabelOnTheRealSegment) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  testing::ScratchDir dir("driver");
  const auto result = run(write_manifest(dir), dir / "runs", testing::real_data_root());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const Hdf5Reader label(dir / "runs/foundation/label.h5");
  EXPECT_EQ(label.integer_attribute("/summary", "samples"), 559);
  EXPECT_EQ(label.string_attribute("/", "stage"), "label");
  const Hdf5Reader align(dir / "runs/foundation/align.h5");
  EXPECT_EQ(align.read_vector("/segments/0/lat_deg").size(), 579);
  EXPECT_EQ(align.string_attribute("/segments/0/can_speed_mps", "units"), "m/s");
}

TEST(Driver, SecondRunSkipsEveryStageAndAChangedSettingRerunsFromThere) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  testing::ScratchDir dir("driver");
  const fs::path manifest = write_manifest(dir);
  ASSERT_EQ(run(manifest, dir / "runs", testing::real_data_root()).exit_code, 0);
  const auto again = run(manifest, dir / "runs", testing::real_data_root());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("[1/3] ingest: up to date"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("[2/3] align: up to date"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("[3/3] label: up to date"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("running"), std::string::npos) << again.output;

  const fs::path changed = write_manifest(dir, "gap_policy = \"keep\"\n");
  const auto third = run(changed, dir / "runs", testing::real_data_root());
  ASSERT_EQ(third.exit_code, 0) << third.output;
  EXPECT_NE(third.output.find("align: up to date"), std::string::npos) << third.output;
  EXPECT_NE(third.output.find("[3/3] label: running"), std::string::npos) << third.output;
  EXPECT_EQ(Hdf5Reader(dir / "runs/foundation/label.h5").integer_attribute("/summary", "samples"), 578);
}

TEST(Driver, TwoFreshRunsGiveBitIdenticalDatasets) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  testing::ScratchDir dir("driver");
  const fs::path manifest = write_manifest(dir);
  ASSERT_EQ(run(manifest, dir / "a", testing::real_data_root()).exit_code, 0);
  ASSERT_EQ(
      testing::run_tool("gnssguard", {"run", manifest.string(), "--out", (dir / "b").string(), "--data-root",
                                      testing::real_data_root().string(), "--threads", "1"})
          .exit_code,
      0);
  for (const char* file : {"ingest.h5", "align.h5", "label.h5"}) {
    std::string difference;
    EXPECT_TRUE(testing::same_datasets(dir / "a/foundation" / file, dir / "b/foundation" / file, &difference))
        << file << ": " << difference;
  }
}

TEST(Driver, UnknownManifestTableIsOneLineAndExitTwo) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  testing::ScratchDir dir("driver");
  const fs::path manifest = write_manifest(dir, "\n[lable]\nsplit = \"counts\"\n");
  const auto result = run(manifest, dir / "runs", testing::real_data_root());
  EXPECT_EQ(result.exit_code, 2);
  const auto lines = testing::non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_NE(lines[0].find("[lable] (line 8): unknown table"), std::string::npos) << lines[0];
}

/// A manifest of every stage from synth on (no data needed), with `extra` appended.
fs::path write_full_pipeline_manifest(const testing::ScratchDir& dir, const std::string& extra) {
  const fs::path path = dir / "full.toml";
  std::ofstream(path)
      << "[experiment]\nname = \"full\"\nstages = [\"synth\", \"ingest\", \"align\", \"label\", "
         "\"train\", \"evaluate\", \"attack-inject\", \"detect\", \"report\"]\n\n"
         "[synth]\nsegments = 2\n\n"
      << extra;
  return path;
}

/// `gnssguard run` on `manifest` must stop before any stage: exit 2, one line naming the manifest
/// and `key`, and no run or report folder.
void expect_stopped_before_any_stage(const testing::ScratchDir& dir, const fs::path& manifest,
                                     const std::string& key) {
  const auto result = testing::run_tool(
      "gnssguard",
      {"run", manifest.string(), "--out", (dir / "runs").string(), "--reports", (dir / "reports").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  const auto lines = testing::non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_NE(lines[0].find(manifest.string()), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(key), std::string::npos) << lines[0];
  EXPECT_FALSE(fs::exists(dir / "runs")) << result.output;
  EXPECT_FALSE(fs::exists(dir / "reports")) << result.output;
}

TEST(Driver, BadDetectKeyStopsTheRunBeforeSynth) {
  testing::ScratchDir dir("driver");
  const fs::path manifest = write_full_pipeline_manifest(dir, "[detect]\nno_such_key = 1\n");
  expect_stopped_before_any_stage(dir, manifest, "detect.no_such_key");
}

TEST(Driver, BadAttackScenarioValueStopsTheRunBeforeSynth) {
  testing::ScratchDir dir("driver");
  const fs::path manifest = write_full_pipeline_manifest(
      dir, "[[attack-inject.scenario]]\ntype = \"freeze\"\nonset_s = \"soon\"\n");
  expect_stopped_before_any_stage(dir, manifest, "onset_s");
}

// An offset belongs to a jump, not to a freeze: a key of another attack type is an error before synth.
TEST(Driver, AttackKeyOfAnotherTypeStopsTheRunBeforeSynth) {
  testing::ScratchDir dir("driver");
  const fs::path manifest =
      write_full_pipeline_manifest(dir, "[[attack-inject.scenario]]\ntype = \"freeze\"\noffset_m = 3.0\n");
  expect_stopped_before_any_stage(dir, manifest, "offset_m");
}

TEST(Driver, UnknownExecutorIsExitTwoNamingTheExecutors) {
  testing::ScratchDir dir("driver");
  const fs::path manifest = write_full_pipeline_manifest(dir, "");
  const auto result = testing::run_tool(
      "gnssguard", {"run", manifest.string(), "--out", (dir / "runs").string(), "--executor", "slurmm"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("local"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("slurm"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir / "runs")) << result.output;
}

class BadSegmentThroughIngest : public ::testing::Test {
 protected:
  BadSegmentThroughIngest() : dir_("ingest-exe"), root_(dir_ / "data"), segment_(root_ / "route/0") {}
  void SetUp() override {
    GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
    testing::copy_real_segment(segment_);
  }
  testing::CommandResult ingest(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> arguments = {"--data", root_.string(), "--out", (dir_ / "ingest.h5").string()};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return testing::run_tool("gnssguard-ingest", arguments);
  }
  testing::ScratchDir dir_;
  fs::path root_;
  fs::path segment_;
};

TEST_F(BadSegmentThroughIngest, TruncatedValueFailsWithOneLineAndNoOutput) {
  const fs::path value = segment_ / "processed_log/CAN/speed/value";
  fs::resize_file(value, 200);
  const auto result = ingest();
  EXPECT_EQ(result.exit_code, 3);
  const auto lines = testing::non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_NE(lines[0].find(value.string() + ": truncated data"), std::string::npos) << lines[0];
  EXPECT_FALSE(fs::exists(dir_ / "ingest.h5"));
  for (const auto& entry : fs::directory_iterator(dir_.path())) EXPECT_EQ(entry.path().filename(), "data");
}

TEST_F(BadSegmentThroughIngest, SkipPolicyWarnsCountsAndKeepsTheGoodSegments) {
  testing::copy_real_segment(root_ / "route/1");
  fs::remove_all(segment_ / "processed_log/IMU/accelerometer");
  std::ofstream(dir_ / "skip.toml") << "[ingest]\non_bad_segment = \"skip\"\n";
  const auto result = ingest({"--manifest", (dir_ / "skip.toml").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("warning: skipped segment"), std::string::npos) << result.output;
  const Hdf5Reader reader(dir_ / "ingest.h5");
  EXPECT_EQ(reader.integer_attribute("/summary", "segments_skipped"), 1);
  EXPECT_EQ(reader.integer_attribute("/summary", "segments_ingested"), 1);
}

}  // namespace
}  // namespace gnssguard
