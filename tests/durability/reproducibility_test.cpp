// Reproducibility of the whole experiments/paper.toml (synth -> ... -> report): two fresh runs at
// 2 threads, and one at 1 thread, hold the same result files with bit-identical datasets
// (provenance attributes, which hold creation times, aside) and byte-identical synthetic .npy
// streams. tests/pipeline checks 1 versus 2 threads on a reduced manifest and a fixed file list;
// this runs the shipped manifest and compares every result file the runs wrote.
#include <gtest/gtest.h>

#include "durability/experiment_runs.hpp"

namespace gnssguard::testing {
namespace {

// One test, so that ctest (one process per test) runs the manifest three times, not six.
TEST(PaperReproducibility, TwoFreshRunsAndOneThreadGiveBitIdenticalResults) {
  ScratchDir dir("reproducibility");
  const fs::path manifest = paper_manifest(dir.path());
  for (const auto& [name, threads] :
       std::vector<std::pair<std::string, int>>{{"first", 2}, {"second", 2}, {"one thread", 1}}) {
    const CommandResult run = run_tool("gnssguard", run_arguments(manifest, dir / name, threads));
    ASSERT_EQ(run.exit_code, 0) << name << ": " << run.output;
  }
  const std::vector<fs::path> files = result_files(dir / "first");
  for (const char* file : {"runs/paper/ingest.h5", "runs/paper/align.h5", "runs/paper/label.h5",
                           "runs/paper/model.h5", "runs/paper/evaluate.h5", "runs/paper/attacks.h5",
                           "runs/paper/detect.h5", "reports/paper/report.h5"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), fs::path(file)), files.end()) << file;
  }
  EXPECT_GT(files.size(), 100u) << "the synthetic tree's .npy streams are compared too";
  for (const std::string& difference : run_differences(dir / "first", dir / "second"))
    ADD_FAILURE() << "second run: " << difference;
  for (const std::string& difference : run_differences(dir / "first", dir / "one thread"))
    ADD_FAILURE() << "one thread: " << difference;
}

}  // namespace
}  // namespace gnssguard::testing
