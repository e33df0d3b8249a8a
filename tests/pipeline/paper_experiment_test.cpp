// experiments/paper.toml end to end on a small synthetic drive set: every stage runs, the paper's
// detector catches the naive exit-ramp spoof at its onset, a re-run does nothing, and 1 and 2
// threads give bit-identical datasets.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "io/hdf5_reader.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

/// paper.toml with fewer synthetic segments and seeds (the same stages and detectors), for speed.
fs::path small_paper_manifest(const testing::ScratchDir& dir) {
  std::ifstream in(fs::path(GNSSGUARD_SOURCE_DIR) / "experiments/paper.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string manifest = text.str();
  manifest = std::regex_replace(manifest, std::regex("segments = 16 "), "segments = 8 ");
  manifest = std::regex_replace(manifest, std::regex("train_count = 4500"), "train_count = 2200");
  manifest = std::regex_replace(manifest, std::regex("validation_count = 1487"), "validation_count = 700");
  manifest = std::regex_replace(manifest, std::regex("seeds = \\[1, 2, 3, 4, 5\\]"), "seeds = [1, 2]");
  // 50 epochs: with Keras's one bias per gate the net converges a little slower than with two
  // (whose doubled bias step sped up the first epochs); at 30 gamma came out at 1.72 m.
  manifest = std::regex_replace(manifest, std::regex("epochs = 100"), "epochs = 50");
  manifest = std::regex_replace(manifest, std::regex("data/routes/"),
                                (fs::path(GNSSGUARD_SOURCE_DIR) / "data/routes/").string());
  const fs::path path = dir / "paper-small.toml";
  std::ofstream(path) << manifest;
  return path;
}

testing::CommandResult run(const fs::path& manifest, const fs::path& out, int threads) {
  return testing::run_tool("gnssguard",
                           {"run", manifest.string(), "--out", (out / "runs").string(), "--reports",
                            (out / "reports").string(), "--threads", std::to_string(threads)});
}

class PaperExperiment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("paper");
    manifest_ = small_paper_manifest(*dir_);
    first_ = run(manifest_, dir_->path() / "a", 2);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path run_file(const char* name) { return dir_->path() / "a/runs/paper" / name; }
  static testing::ScratchDir* dir_;
  static fs::path manifest_;
  static testing::CommandResult first_;
};
testing::ScratchDir* PaperExperiment::dir_ = nullptr;
fs::path PaperExperiment::manifest_;
testing::CommandResult PaperExperiment::first_;

TEST_F(PaperExperiment, EveryStageRunsAndTheReportIsWritten) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  for (const char* file :
       {"ingest.h5", "align.h5", "label.h5", "model.h5", "evaluate.h5", "attacks.h5", "detect.h5"}) {
    EXPECT_TRUE(fs::exists(run_file(file))) << file;
  }
  EXPECT_TRUE(fs::exists(dir_->path() / "a/reports/paper/index.html"));
}

// The naive spoofer replays the ramp one KML vertex (10 m apart) per fix: its first step starts
// from the receiver's biased position and may be short, the next one cannot be.
TEST_F(PaperExperiment, PaperDetectorCatchesTheNaiveExitRampWithinTwoFixes) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const Hdf5Reader detect(run_file("detect.h5"));
  const auto scenario = detect.read_strings("/results/scenario");
  const auto detector = detect.read_strings("/results/detector");
  const Eigen::MatrixXd table = detect.read_matrix("/results/table", 5);
  bool seen = false;
  for (std::size_t r = 0; r < scenario.size(); ++r) {
    if (scenario[r] == "exit_ramp_naive" && detector[r] == "paper") {
      seen = true;
      EXPECT_EQ(table(static_cast<Eigen::Index>(r), 0), 1.0);
      EXPECT_GE(table(static_cast<Eigen::Index>(r), 1), 0.0);
      EXPECT_LT(table(static_cast<Eigen::Index>(r), 1), 0.25);
    }
  }
  EXPECT_TRUE(seen);
  const double gamma = detect.number_attribute("/detectors/paper", "threshold");
  EXPECT_GT(gamma, 1.5);
  EXPECT_LT(gamma, 1.7);
}

TEST_F(PaperExperiment, CleanTestDrivesRaiseNoPaperAlarm) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const Hdf5Reader detect(run_file("detect.h5"));
  EXPECT_GT(detect.number_attribute("/clean/paper", "clean_hours"), 0.0);
  EXPECT_EQ(detect.integer_attribute("/clean/paper", "alarm_events"), 0);
}

TEST_F(PaperExperiment, SecondRunDoesNothing) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const auto again = run(manifest_, dir_->path() / "a", 2);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output.find("running"), std::string::npos) << again.output;
}

TEST_F(PaperExperiment, OneAndTwoThreadsGiveBitIdenticalDatasets) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const auto single = run(manifest_, dir_->path() / "b", 1);
  ASSERT_EQ(single.exit_code, 0) << single.output;
  for (const char* file : {"ingest.h5", "align.h5", "label.h5", "model.h5", "attacks.h5", "detect.h5"}) {
    std::string difference;
    EXPECT_TRUE(testing::same_datasets(run_file(file), dir_->path() / "b/runs/paper" / file, &difference))
        << file << ": " << difference;
  }
  // evaluate.h5 holds a measured latency attribute, not a dataset: its datasets must match too.
  std::string difference;
  EXPECT_TRUE(
      testing::same_datasets(run_file("evaluate.h5"), dir_->path() / "b/runs/paper/evaluate.h5", &difference))
      << difference;
}

// Users read the outputs with other tools: every file must open in h5dump and in h5py, every dataset
// and attribute must be readable there (Debian's hdf5-tools and python3-h5py).
TEST_F(PaperExperiment, EveryOutputOpensInH5dumpAndH5py) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const char* read_everything =
      "import sys, h5py\n"
      "def visit(name, item):\n"
      "    for key in item.attrs: item.attrs[key]\n"
      "    if isinstance(item, h5py.Dataset): item[()]\n"
      "with h5py.File(sys.argv[1], 'r') as f:\n"
      "    [f.attrs[key] for key in f.attrs]\n"
      "    f.visititems(visit)\n"
      "    print('datasets', sum(1 for _ in f.values()))\n";
  for (const char* file :
       {"ingest.h5", "align.h5", "label.h5", "model.h5", "evaluate.h5", "attacks.h5", "detect.h5"}) {
    const auto dump =
        testing::run_command("h5dump", {"-o", (dir_->path() / "dump.txt").string(), run_file(file).string()});
    EXPECT_EQ(dump.exit_code, 0) << file << ": " << dump.output;
    const auto python =
        testing::run_command("/usr/bin/python3", {"-c", read_everything, run_file(file).string()});
    EXPECT_EQ(python.exit_code, 0) << file << ": " << python.output;
  }
}

}  // namespace
}  // namespace gnssguard
