// Crash safety: the driver running experiments/paper.toml is killed with SIGKILL (with the stage it
// is running: the whole process group) at several points: a chosen time after a chosen stage has
// started (times measured on an uninterrupted run, so that the kill lands inside the stage). After
// each kill, every output that passes the driver's up-to-date check must be complete (the same
// datasets as the uninterrupted run); the next run must finish with the same results. SIGINT during
// a run must stop the stage with exit 130, a message, and no output file. (Release only, ctest label
// durability: each paper run takes about a minute under the sanitizers.)
#include <gtest/gtest.h>

#include <thread>

#include "core/manifest.hpp"
#include "experiment/experiment.hpp"
#include "durability/experiment_runs.hpp"

namespace gnssguard::testing {
namespace {

class CrashSafety : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("crash safety");
    manifest_ = paper_manifest(dir_->path());
    reference_ = run_tool("gnssguard", run_arguments(manifest_, dir_->path() / "reference", 2));
  }
  static void TearDownTestSuite() { delete dir_; }

  /// The stages whose outputs the driver would now skip as up to date in `out`.
  static std::vector<StagePlan> up_to_date_stages(const fs::path& out) {
    const Manifest manifest = Manifest::load(manifest_);
    ExperimentOverrides overrides;
    overrides.runs_dir = out / "runs";
    overrides.reports_dir = out / "reports";
    const ExperimentSettings settings = read_experiment(manifest, overrides);
    std::vector<StagePlan> current;
    for (const StagePlan& plan : plan_experiment(settings)) {
      if (stage_up_to_date(plan, manifest, settings.seed)) current.push_back(plan);
    }
    return current;
  }

  /// Kills the run `delay` after the driver printed `stage_line`, checks what is left, resumes it.
  static void kill_check_and_resume(const std::string& stage_line, std::chrono::milliseconds delay) {
    ASSERT_EQ(reference_.exit_code, 0) << reference_.output;
    const fs::path out = dir_->path() / ("killed in stage " + stage_line.substr(1, 1));  // "[5/9] ..." -> 5
    fs::create_directories(out);
    {
      ToolProcess driver("gnssguard", run_arguments(manifest_, out, 2), out / "killed.log");
      ASSERT_TRUE(driver.started());
      const auto start = std::chrono::steady_clock::now();
      while (read_text(out / "killed.log").find(stage_line) == std::string::npos && seconds_since(start) < 300.0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      std::this_thread::sleep_for(delay);
      driver.signal_group(SIGKILL);
      EXPECT_EQ(driver.wait(), 128 + SIGKILL) << "the run ended before the kill: " << read_text(out / "killed.log");
      EXPECT_EQ(read_text(out / "killed.log").find("done in", read_text(out / "killed.log").find(stage_line)), std::string::npos)
          << "the kill did not land inside the stage: " << read_text(out / "killed.log");
    }
    for (const StagePlan& plan : up_to_date_stages(out)) {
      // Folder outputs (synth tree, report) are compared file by file below; .h5 outputs here.
      if (plan.output.extension() != ".h5") continue;
      const fs::path reference = dir_->path() / "reference" / fs::relative(plan.output, out);
      std::string difference;
      EXPECT_TRUE(same_datasets(reference, plan.output, &difference))
          << plan.stage << " passes the up-to-date check but is not the finished output: " << difference;
    }
    const CommandResult resumed = run_tool("gnssguard", run_arguments(manifest_, out, 2));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    for (const std::string& difference : run_differences(dir_->path() / "reference", out)) ADD_FAILURE() << difference;
  }

  static ScratchDir* dir_;
  static fs::path manifest_;
  static CommandResult reference_;
};
ScratchDir* CrashSafety::dir_ = nullptr;
fs::path CrashSafety::manifest_;
CommandResult CrashSafety::reference_;

// Uninterrupted (Release, 2 shared cores): synth 0.2 s, train 0.7 s, evaluate 2.5 s, report 1.4 s.
// The delays land at about half of each; a loaded machine only makes the stage longer. One test
// for the four points, so that ctest (one process per test) makes the reference run once.
TEST_F(CrashSafety, KilledInSynthTrainEvaluateOrReportLeavesOnlyFinishedOutputsAndResumes) {
  const std::vector<std::pair<std::string, std::chrono::milliseconds>> kill_points = {
      {"[1/9] synth: running", std::chrono::milliseconds(100)},     // writing the synthetic tree
      {"[5/9] train: running", std::chrono::milliseconds(300)},     // training the LSTM
      {"[6/9] evaluate: running", std::chrono::milliseconds(1200)}, // five seeds
      {"[9/9] report: running", std::chrono::milliseconds(700)},    // drawing figures
  };
  for (const auto& [stage_line, delay] : kill_points) {
    SCOPED_TRACE(stage_line);
    kill_check_and_resume(stage_line, delay);
  }
}

// A Ctrl-C in the terminal reaches the driver and the stage it runs (one process group).
TEST(Interrupt, SigintDuringARunStopsTheStageWithItsMessageAndLeavesNoOutput) {
  ScratchDir dir("interrupt");
  const fs::path manifest = paper_manifest(dir.path());
  ToolProcess driver("gnssguard", run_arguments(manifest, dir.path(), 2), dir / "run.log");
  ASSERT_TRUE(driver.started());
  const auto start = std::chrono::steady_clock::now();
  while (read_text(dir / "run.log").find("[6/9] evaluate: running") == std::string::npos && seconds_since(start) < 300.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // evaluate takes 2.5 s
  driver.signal_group(SIGINT);
  EXPECT_EQ(driver.wait(), 130);  // the driver dies of SIGINT (128 + 2) as the stage exits with 130
  const std::string output = read_text(dir / "run.log");
  EXPECT_NE(output.find("interrupted: stopped before writing any output"), std::string::npos) << output;
  EXPECT_EQ(output.find("[6/9] evaluate: done"), std::string::npos) << output;
  for (const auto& entry : fs::directory_iterator(dir / "runs/paper")) {
    EXPECT_EQ(entry.path().filename().string().rfind("evaluate.h5", 0), std::string::npos) << "left behind: " << entry.path();
  }
}

}  // namespace
}  // namespace gnssguard::testing
