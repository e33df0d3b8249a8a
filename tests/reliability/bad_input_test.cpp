// Every case of the bad-input corpus (bad_corpus.hpp) through the real stage executables: a
// non-zero exit with the case's code, exactly one error line naming the file (and the dataset or
// key) and the problem, no output left behind (neither the file nor its .partial), and no
// sanitizer report. Then the odd inputs that must simply work.
#include <gtest/gtest.h>

#include "bad_corpus.hpp"
#include "io/hdf5_reader.hpp"

namespace gnssguard::testing {
namespace {

class BadInput : public ::testing::TestWithParam<BadInputCase> {
 protected:
  static void SetUpTestSuite() {
    GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
    scratch_ = new ScratchDir("bad input");
    const fs::path good = scratch_->path() / "good outputs";
    good_.ingest_h5 = good / "ingest.h5";
    good_.align_h5 = good / "align.h5";
    good_.label_h5 = good / "label.h5";
    ingest_ = run_tool("gnssguard-ingest",
                       {"--data", real_data_root().string(), "--out", good_.ingest_h5.string()});
    run_tool("gnssguard-align", {"--ingest", good_.ingest_h5.string(), "--out", good_.align_h5.string()});
    run_tool("gnssguard-label", {"--align", good_.align_h5.string(), "--out", good_.label_h5.string()});
  }
  static void TearDownTestSuite() { delete scratch_; }

  static ScratchDir* scratch_;
  static GoodOutputs good_;
  static CommandResult ingest_;
};
ScratchDir* BadInput::scratch_ = nullptr;
GoodOutputs BadInput::good_;
CommandResult BadInput::ingest_;

bool mentions_sanitizer(const std::string& output) {
  return output.find("Sanitizer") != std::string::npos || output.find("runtime error:") != std::string::npos;
}

TEST_P(BadInput, FailsWithOneLineNamingFileAndProblemAndLeavesNoOutput) {
  ASSERT_TRUE(fs::exists(good_.label_h5)) << "good outputs were not made: " << ingest_.output;
  const BadInputCase& bad = GetParam();
  const fs::path folder = scratch_->path() / ("case " + bad.name);
  fs::create_directories(folder / "out");
  const StageRun run = bad.make(folder, good_);
  const CommandResult result = run_tool(run.tool, run.arguments);

  EXPECT_EQ(result.exit_code, bad.exit_code) << result.output;
  EXPECT_FALSE(mentions_sanitizer(result.output)) << result.output;
  const std::vector<std::string> lines = non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_EQ(lines[0].rfind(run.tool + ": error: ", 0), 0u) << lines[0];
  for (std::string word : bad.expected_words) {
    if (word == "{file}") word = bad.file_of(folder).string();
    EXPECT_NE(lines[0].find(word), std::string::npos) << "missing '" << word << "' in: " << lines[0];
  }
  EXPECT_FALSE(fs::exists(run.output));
  for (const auto& entry : fs::directory_iterator(run.output.parent_path())) {
    ADD_FAILURE() << "left behind: " << entry.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(bad_input_cases()),
                         [](const ::testing::TestParamInfo<BadInputCase>& case_info) {
                           return case_info.param.name;
                         });

// Odd inputs that are fine: the result must be the same as from the real segment as published.
class OddInput : public ::testing::Test {
 protected:
  OddInput() : dir_("odd input") {}
  CommandResult ingest(const fs::path& root, const fs::path& output) {
    return run_tool("gnssguard-ingest", {"--data", root.string(), "--out", output.string()});
  }
  ScratchDir dir_;
};

TEST_F(OddInput, RouteFolderRenamedWithUnderscoreForPipeIngestsTheSameStreams) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const fs::path renamed = dir_ / "data/Chunk_1/b0c9d2329ad1606b_2018-08-02--08-34-47/40";
  copy_real_segment(renamed);
  const CommandResult reference = ingest(real_data_root(), dir_ / "reference.h5");
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const CommandResult result = ingest(dir_ / "data", dir_ / "renamed.h5");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::string difference;
  EXPECT_TRUE(same_datasets(dir_ / "reference.h5", dir_ / "renamed.h5", &difference)) << difference;
  EXPECT_NE(
      Hdf5Reader(dir_ / "renamed.h5").string_attribute("/segments/0", "source").find("b0c9d2329ad1606b_2018"),
      std::string::npos);
}

TEST_F(OddInput, SegmentWithoutOptionalStreamsRunsIngestAlignAndLabel) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const fs::path segment = dir_ / "data/route/0";
  copy_real_segment(segment);
  fs::remove_all(segment / "processed_log/IMU/gyro");
  fs::remove_all(segment / "processed_log/CAN/wheel_speed");
  fs::remove_all(segment / "global_pose");
  const CommandResult ingested = ingest(dir_ / "data", dir_ / "ingest.h5");
  ASSERT_EQ(ingested.exit_code, 0) << ingested.output;
  const Hdf5Reader streams(dir_ / "ingest.h5");
  EXPECT_FALSE(streams.has("/segments/0/imu_gyro"));
  EXPECT_FALSE(streams.has("/segments/0/can_wheel_speed"));
  EXPECT_FALSE(streams.has("/segments/0/global_pose"));
  const CommandResult aligned = run_tool(
      "gnssguard-align", {"--ingest", (dir_ / "ingest.h5").string(), "--out", (dir_ / "align.h5").string()});
  ASSERT_EQ(aligned.exit_code, 0) << aligned.output;
  EXPECT_FALSE(Hdf5Reader(dir_ / "align.h5").has("/segments/0/gyro_down_radps"));
  const CommandResult labelled = run_tool(
      "gnssguard-label", {"--align", (dir_ / "align.h5").string(), "--out", (dir_ / "label.h5").string()});
  ASSERT_EQ(labelled.exit_code, 0) << labelled.output;
  EXPECT_EQ(Hdf5Reader(dir_ / "label.h5").integer_attribute("/summary", "samples"), 559);
}

TEST_F(OddInput, PathsWithSpacesWorkThroughTheDriver) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const fs::path data = dir_ / "my data/route one";
  copy_real_segment(data / "0");
  const fs::path manifest = dir_ / "my manifests/foundation run.toml";
  fs::create_directories(manifest.parent_path());
  std::ofstream(manifest)
      << "[experiment]\nname = \"with spaces\"\nstages = [\"ingest\", \"align\", \"label\"]\n";
  const CommandResult result =
      run_tool("gnssguard", {"run", manifest.string(), "--out", (dir_ / "my runs").string(), "--data-root",
                             (dir_ / "my data").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(Hdf5Reader(dir_ / "my runs/with spaces/label.h5").integer_attribute("/summary", "samples"), 559);
}

}  // namespace
}  // namespace gnssguard::testing
