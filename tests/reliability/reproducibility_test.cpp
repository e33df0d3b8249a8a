// Reproducibility of the whole experiments/paper.toml (synth -> ... -> report): two fresh runs at
// 2 threads, and one at 1 thread, hold the same result files with bit-identical datasets
// (provenance attributes, which hold creation times, aside) and byte-identical synthetic .npy
// streams. tests/pipeline checks 1 versus 2 threads on a reduced manifest and a fixed file list;
// this runs the shipped manifest and compares every result file the runs wrote.
#include <gtest/gtest.h>

#include "experiment_runs.hpp"

namespace gnssguard::testing {
namespace {

class PaperReproducibility : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("reproducibility");
    const fs::path manifest = paper_manifest(dir_->path());
    first_ = run_tool("gnssguard", run_arguments(manifest, dir_->path() / "first", 2));
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path out(const char* name) { return dir_->path() / name; }

  static ScratchDir* dir_;
  static CommandResult first_;
};
ScratchDir* PaperReproducibility::dir_ = nullptr;
CommandResult PaperReproducibility::first_;

TEST_F(PaperReproducibility, FirstRunWritesEveryStagesResults) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const std::vector<fs::path> files = result_files(out("first"));
  for (const char* file : {"runs/paper/ingest.h5", "runs/paper/align.h5", "runs/paper/label.h5", "runs/paper/model.h5",
                           "runs/paper/evaluate.h5", "runs/paper/attacks.h5", "runs/paper/detect.h5", "reports/paper/report.h5"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), fs::path(file)), files.end()) << file;
  }
  EXPECT_GT(files.size(), 100u) << "the synthetic tree's .npy streams are compared too";
}

TEST_F(PaperReproducibility, SecondFreshRunGivesBitIdenticalResults) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const CommandResult second = run_tool("gnssguard", run_arguments(paper_manifest(dir_->path()), out("second"), 2));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  for (const std::string& difference : run_differences(out("first"), out("second"))) ADD_FAILURE() << difference;
}

TEST_F(PaperReproducibility, OneThreadGivesBitIdenticalResultsToTwo) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const CommandResult single = run_tool("gnssguard", run_arguments(paper_manifest(dir_->path()), out("one thread"), 1));
  ASSERT_EQ(single.exit_code, 0) << single.output;
  for (const std::string& difference : run_differences(out("first"), out("one thread"))) ADD_FAILURE() << difference;
}

}  // namespace
}  // namespace gnssguard::testing
