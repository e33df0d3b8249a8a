// Crash safety: the driver running experiments/paper.toml is killed with SIGKILL (with the stage it
// is running: the whole process group) inside several stages: half-way through the stage's duration
// in an uninterrupted run, and sooner when the stage finished first this time. After
// each kill, every output that passes the driver's up-to-date check must be complete (the same
// datasets as the uninterrupted run); the next run must finish with the same results. SIGINT during
// a run must stop the stage with exit 130, a message, and no output file. (Release only, ctest label
// durability: each paper run takes about a minute under the sanitizers.)
#include <gtest/gtest.h>

#include <thread>

#include "core/manifest.hpp"
#include "durability/experiment_runs.hpp"
#include "experiment/experiment.hpp"

namespace gnssguard::testing {
namespace {

struct SignalledRun {
  int exit_code = -1;  ///< 128 + the signal when the run died of it
  std::string log;     ///< the driver's and stages' output
};

/// Runs `manifest` in `out` and sends `signal_number` to the run's process group `delay` after the
/// driver printed `stage_line` ("[6/9] evaluate: running").
SignalledRun signal_during_stage(const fs::path& manifest, const fs::path& out, const std::string& stage_line,
                                 std::chrono::milliseconds delay, int signal_number) {
  fs::create_directories(out);
  const fs::path log = out / "run.log";
  ToolProcess driver("gnssguard", run_arguments(manifest, out, 2), log);
  EXPECT_TRUE(driver.started());
  const auto start = std::chrono::steady_clock::now();
  while (read_text(log).find(stage_line) == std::string::npos && seconds_since(start) < 300.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(delay);
  driver.signal_group(signal_number);
  const int exit_code = driver.wait();
  return {exit_code, read_text(log)};
}

/// True when `log` shows the stage of `stage_line` still running (no "done in" after it).
bool stopped_inside_stage(const std::string& log, const std::string& stage_line) {
  return log.find("done in", log.find(stage_line)) == std::string::npos;
}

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

  /// How long the uninterrupted run took in the stage that prints `stage_line` ("[5/9] train: running").
  static std::chrono::milliseconds reference_stage_duration(const std::string& stage_line) {
    const std::string done_line = stage_line.substr(0, stage_line.rfind("running")) + "done in ";
    const std::size_t at = reference_.output.find(done_line);
    if (at == std::string::npos) return std::chrono::milliseconds(0);
    const double seconds = std::stod(reference_.output.substr(at + done_line.size()));
    return std::chrono::milliseconds(static_cast<long>(seconds * 1000.0));
  }

  /// Kills the run inside the stage that prints `stage_line`, checks what is left, resumes it. The
  /// kill comes at half the stage's duration in the reference run; when the machine was faster this
  /// time and the stage finished first, it is tried again sooner (a quarter, an eighth, ... and at
  /// last right after the stage started), so the test never depends on the machine's speed.
  static void kill_check_and_resume(const std::string& stage_line) {
    ASSERT_EQ(reference_.exit_code, 0) << reference_.output;
    std::chrono::milliseconds delay = reference_stage_duration(stage_line) / 2;
    fs::path out;
    SignalledRun killed;
    bool landed = false;
    for (int attempt = 1; attempt <= 5 && !landed; ++attempt) {
      out = dir_->path() / attempt_folder(stage_line, attempt);
      killed = signal_during_stage(manifest_, out, stage_line,
                                   attempt == 5 ? std::chrono::milliseconds(0) : delay, SIGKILL);
      landed = killed.exit_code == 128 + SIGKILL && stopped_inside_stage(killed.log, stage_line);
      delay /= 2;
    }
    ASSERT_TRUE(landed) << "no kill landed inside the stage: " << killed.log;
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
    for (const std::string& difference : run_differences(dir_->path() / "reference", out))
      ADD_FAILURE() << difference;
  }

  /// "[5/9] train: running", attempt 2 -> "killed in stage 5, attempt 2".
  static std::string attempt_folder(const std::string& stage_line, int attempt) {
    return "killed in stage " + stage_line.substr(1, 1) + ", attempt " + std::to_string(attempt);
  }

  static ScratchDir* dir_;
  static fs::path manifest_;
  static CommandResult reference_;
};
ScratchDir* CrashSafety::dir_ = nullptr;
fs::path CrashSafety::manifest_;
CommandResult CrashSafety::reference_;

// Each kill lands at about half of the stage's duration in the reference run (synth, train,
// evaluate's five seeds, report's figures). One test for the four points, so that ctest (one
// process per test) makes the reference run once.
TEST_F(CrashSafety, KilledInSynthTrainEvaluateOrReportLeavesOnlyFinishedOutputsAndResumes) {
  for (const std::string stage_line :
       {"[1/9] synth: running", "[5/9] train: running", "[6/9] evaluate: running", "[9/9] report: running"}) {
    SCOPED_TRACE(stage_line);
    kill_check_and_resume(stage_line);
  }
}

/// The partial trees of `<folder>/tree` a synth left: "tree.partial-<pid>".
std::vector<fs::path> partial_trees(const fs::path& folder) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "tree.partial-";
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() &&
        name.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
      found.push_back(entry.path());
    }
  }
  return found;
}

// A synth killed while it writes leaves its tree at `<out>.partial-<pid>` and nothing at <out>; the
// next synth of the same folder removes it (its process is gone) and writes the whole tree. 400
// segments take several seconds; the kill comes as soon as the partial tree appears.
TEST(KilledSynth, LeavesItsPartialTreeWhichTheNextSynthRemoves) {
  ScratchDir dir("killed synth");
  const fs::path out = dir / "tree";
  std::vector<fs::path> partials;
  {
    ToolProcess synth("gnssguard-synth", {"--out", out.string(), "--segments", "400", "--seed", "1"},
                      dir / "synth.log");
    ASSERT_TRUE(synth.started());
    const auto start = std::chrono::steady_clock::now();
    while ((partials = partial_trees(dir.path())).empty() && seconds_since(start) < 60.0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    synth.signal_group(SIGKILL);
    ASSERT_EQ(synth.wait(), 128 + SIGKILL)
        << "synth finished before the kill: " << read_text(dir / "synth.log");
  }
  ASSERT_EQ(partials.size(), 1u) << "no tree.partial-<pid> while synth ran";
  EXPECT_TRUE(fs::is_directory(partials.front()));
  EXPECT_FALSE(fs::exists(out));
  const CommandResult again =
      run_tool("gnssguard-synth", {"--out", out.string(), "--segments", "2", "--seed", "1"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(partial_trees(dir.path()).empty()) << "the killed synth's tree was left";
  EXPECT_TRUE(fs::exists(out / "synth.h5"));
}

// A Ctrl-C in the terminal reaches the driver and the stage it runs (one process group). It comes
// 800 ms into evaluate (about 2.5 s uninterrupted); if evaluate was done by then, sooner.
TEST(Interrupt, SigintDuringARunStopsTheStageWithItsMessageAndLeavesNoOutput) {
  ScratchDir dir("interrupt");
  const fs::path manifest = paper_manifest(dir.path());
  std::chrono::milliseconds delay(800);
  for (int attempt = 1; attempt <= 5; ++attempt, delay /= 4) {
    const fs::path out = dir / ("attempt " + std::to_string(attempt));
    const SignalledRun run = signal_during_stage(manifest, out, "[6/9] evaluate: running", delay, SIGINT);
    if (run.log.find("[6/9] evaluate: done") != std::string::npos) continue;  // too late: try sooner
    EXPECT_EQ(run.exit_code, 130);  // the driver dies of SIGINT (128 + 2) as the stage exits with 130
    EXPECT_NE(run.log.find("interrupted: stopped before writing any output"), std::string::npos) << run.log;
    for (const auto& entry : fs::directory_iterator(out / "runs/paper")) {
      EXPECT_EQ(entry.path().filename().string().rfind("evaluate.h5", 0), std::string::npos)
          << "left behind: " << entry.path();
    }
    return;
  }
  ADD_FAILURE() << "evaluate finished before every SIGINT";
}

}  // namespace
}  // namespace gnssguard::testing
