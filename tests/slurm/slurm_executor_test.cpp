// `gnssguard run --executor slurm`, `status` and `cancel` on a real Slurm cluster: the one-node
// cluster of scripts/slurm-local.sh, which `make test-slurm` starts and stops. Without a cluster
// (sinfo does not answer) the tests skip with one line, unless GNSSGUARD_REQUIRE_SLURM is set (as
// make test-slurm sets it), when they fail. The no-sbatch test needs no cluster.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "experiment/slurm_commands.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

#define SKIP_WITHOUT_SLURM()                                     \
  do {                                                           \
    if (const std::string why = slurm_missing(); !why.empty()) { \
      if (std::getenv("GNSSGUARD_REQUIRE_SLURM")) FAIL() << why; \
      GTEST_SKIP() << why;                                       \
    }                                                            \
  } while (false)

std::string slurm_missing() {
  if (!on_path("sbatch") || !on_path("sinfo"))
    return "needs Slurm's sbatch and sinfo on PATH (make test-slurm starts a local cluster)";
  if (run_captured("sinfo", {"--noheader"}).exit_code != 0)
    return "no Slurm controller answers sinfo (bash scripts/slurm-local.sh start)";
  return "";
}

const fs::path kSource = GNSSGUARD_SOURCE_DIR;

std::string read_text(const fs::path& path) {
  std::ifstream stream(path);
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// sweep.csv as rows of cells, the timing column train_seconds left out (it differs between any two runs).
std::vector<std::vector<std::string>> table_without_timing(const fs::path& csv) {
  const testing::CommandResult result = testing::run_command(
      "/usr/bin/python3", {"-c",
                           "import csv,sys\n"
                           "rows=list(csv.reader(open(sys.argv[1])))\n"
                           "drop=[i for i,n in enumerate(rows[0]) if n.endswith('_seconds')]\n"
                           "for r in rows: print('|'.join(c for i,c in enumerate(r) if i not in drop))\n",
                           csv.string()});
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : testing::non_empty_lines(result.output)) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, '|');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

/// A run's "status" cell, or its "failure" ("failed_stage exit_code"), in sweep.csv.
std::string status_of(const std::string& column, const fs::path& csv, const std::string& run_id) {
  for (const auto& row : table_without_timing(csv)) {
    if (!row.empty() && row[0] == run_id) return column == "status" ? row.at(1) : row.at(2) + " " + row.at(3);
  }
  return "(no row)";
}

testing::CommandResult gnssguard(const fs::path& bin, const std::vector<std::string>& arguments) {
  return testing::run_command((bin / "gnssguard").string(), arguments);
}

TEST(SlurmExecutor, WithoutSbatchOnPathTheErrorIsOneLineAndExitTwo) {
  testing::ScratchDir dir("slurm-nosbatch");
  fs::create_directories(dir / "empty");
  const testing::CommandResult result = testing::run_command(
      "env", {"PATH=" + (dir / "empty").string(), (fs::path(GNSSGUARD_BIN_DIR) / "gnssguard").string(), "run",
              (kSource / "tests/data/slurm/sweep-tiny.toml").string(), "--out", (dir / "runs").string(),
              "--executor", "slurm"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  ASSERT_EQ(testing::non_empty_lines(result.output).size(), 1u) << result.output;
  EXPECT_NE(result.output.find("sbatch is not on PATH"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir / "runs")) << "nothing may be written when nothing can be submitted";
}

TEST(SlurmExecutor, HiddenUnitsSweepThroughJobArraysEqualsTheLocalRunAndASecondSubmissionSubmitsNothing) {
  SKIP_WITHOUT_SLURM();
  testing::ScratchDir dir("slurm-hidden-units");
  const fs::path bin = GNSSGUARD_BIN_DIR;
  const std::string manifest = (kSource / "experiments/sweep-hidden-units.toml").string();
  const auto local = gnssguard(bin, {"run", manifest, "--out", (dir / "local").string(), "--reports",
                                     (dir / "reports-local").string()});
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const auto slurm = gnssguard(bin, {"run", manifest, "--out", (dir / "slurm").string(), "--reports",
                                     (dir / "reports-slurm").string(), "--executor", "slurm", "--wait"});
  ASSERT_EQ(slurm.exit_code, 0) << slurm.output;
  EXPECT_NE(slurm.output.find("(array of 12 tasks)"), std::string::npos) << slurm.output;

  const fs::path local_run = dir / "local/sweep-hidden-units", slurm_run = dir / "slurm/sweep-hidden-units";
  EXPECT_EQ(table_without_timing(slurm_run / "sweep.csv"), table_without_timing(local_run / "sweep.csv"));
  EXPECT_EQ(table_without_timing(slurm_run / "sweep.csv").size(), 13u);
  // Every dataset bit for bit; sweep.h5's /table holds train_seconds, the one timing that differs.
  const auto compared = testing::run_command(
      "/usr/bin/python3",
      {(kSource / "scripts/compare-runs.py").string(), local_run.string(), slurm_run.string()});
  for (const std::string& line : testing::non_empty_lines(compared.output)) {
    const bool allowed = line.ends_with(": identical") || line == "sweep.h5: 1 difference(s)" ||
                         line.starts_with("  /table: values differ");
    EXPECT_TRUE(allowed) << line << "\n" << compared.output;
  }
  EXPECT_GE(count(compared.output, ": identical"), 28u)
      << compared.output;  // 4 shared + 12 x (model, evaluate)

  const std::string script = read_text(slurm_run / "slurm/runs.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-11\n"), std::string::npos) << script;
  EXPECT_NE(script.find("gnssguard-train --manifest"), std::string::npos) << script;
  for (int task = 0; task < 12; ++task) {
    const auto outcomes = std::regex(R"(runs-\d+_)" + std::to_string(task) + R"(\.outcome)");
    int found = 0;
    for (const auto& file : fs::directory_iterator(slurm_run / "slurm")) {
      if (!std::regex_match(file.path().filename().string(), outcomes)) continue;
      ++found;
      EXPECT_NE(read_text(file.path()).find("exit_code=0\n"), std::string::npos) << file.path();
    }
    EXPECT_EQ(found, 1) << "array task " << task;
  }

  const std::string jobs_before = read_text(slurm_run / "slurm/jobs.tsv");
  const auto again = gnssguard(bin, {"run", manifest, "--out", (dir / "slurm").string(), "--reports",
                                     (dir / "reports-slurm").string(), "--executor", "slurm", "--wait"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("nothing to submit"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("submitted"), std::string::npos) << again.output;
  EXPECT_EQ(read_text(slurm_run / "slurm/jobs.tsv"), jobs_before);
}

/// A bin folder whose gnssguard-train fails (exit 3) for the run with train.seed=2 and runs the real
/// one otherwise; the driver is copied so that it finds its stages there.
fs::path bin_with_failing_run(const testing::ScratchDir& dir) {
  const fs::path bin = dir / "bin", real = GNSSGUARD_BIN_DIR;
  fs::create_directories(bin);
  fs::copy_file(real / "gnssguard", bin / "gnssguard");
  for (const auto& file : fs::directory_iterator(real)) {
    const std::string name = file.path().filename().string();
    if (name.starts_with("gnssguard-") && name != "gnssguard-train")
      fs::create_symlink(file.path(), bin / name);
  }
  std::ofstream(bin / "gnssguard-train") << "#!/bin/bash\n"
                                            "case \"$*\" in *train.seed=2/*) echo 'gnssguard-train: error: "
                                            "failure made by the test' >&2; exit 3 ;; esac\n"
                                            "exec "
                                         << (real / "gnssguard-train").string() << " \"$@\"\n";
  fs::permissions(bin / "gnssguard-train", fs::perms::owner_all);
  return bin;
}

TEST(SlurmExecutor, AFailedRunIsFailedInStatusAndTableAndResubmittingRunsOnlyThatRun) {
  SKIP_WITHOUT_SLURM();
  testing::ScratchDir dir("slurm-failure");
  const fs::path bin = bin_with_failing_run(dir);
  const std::string manifest = (kSource / "tests/data/slurm/sweep-tiny.toml").string();
  const std::vector<std::string> where = {"--out", (dir / "runs").string(), "--reports",
                                          (dir / "reports").string()};
  auto with = [&](std::vector<std::string> arguments) {
    arguments.insert(arguments.end(), where.begin(), where.end());
    return arguments;
  };

  const auto first =
      gnssguard(bin, with({"run", manifest, "--threads", "1", "--executor", "slurm", "--wait"}));
  EXPECT_EQ(first.exit_code, 3) << first.output;
  EXPECT_TRUE(std::regex_search(
      first.output,
      std::regex(
          R"(failed: job \d+_1 \(runs, run train\.seed=2\): failed at train \(exit 3\); log .*runs-\d+_1\.log)")))
      << first.output;
  const fs::path csv = dir / "runs/slurm-tiny/sweep.csv";
  EXPECT_EQ(status_of("status", csv, "train.seed=2"), "failed");
  EXPECT_EQ(status_of("failure", csv, "train.seed=2"), "train 3");
  EXPECT_EQ(status_of("status", csv, "train.seed=1"), "ok");
  EXPECT_EQ(status_of("status", csv, "train.seed=3"), "ok");

  const auto status = gnssguard(bin, with({"status", manifest}));
  ASSERT_EQ(status.exit_code, 0) << status.output;
  EXPECT_TRUE(std::regex_search(
      status.output,
      std::regex(
          R"(run 2/3 train\.seed=2:\n  train +failed \(job \d+_1, exit 3, [^)]*\); log \S+runs-\d+_1\.log\n  evaluate +not run)")))
      << status.output;
  EXPECT_EQ(count(status.output, " done\n"), 8u) << status.output;  // 4 shared + 2 runs x 2

  fs::remove(bin / "gnssguard-train");
  fs::create_symlink(fs::path(GNSSGUARD_BIN_DIR) / "gnssguard-train", bin / "gnssguard-train");
  const auto fixed =
      gnssguard(bin, with({"run", manifest, "--threads", "1", "--executor", "slurm", "--wait"}));
  ASSERT_EQ(fixed.exit_code, 0) << fixed.output;
  EXPECT_EQ(count(fixed.output, ": array task "), 1u) << fixed.output;
  EXPECT_NE(fixed.output.find("run 2/3 train.seed=2: array task 0: train evaluate"), std::string::npos)
      << fixed.output;
  EXPECT_EQ(count(fixed.output, "\nsubmitted "), 2u) << fixed.output;  // the array and the table
  EXPECT_NE(read_text(dir / "runs/slurm-tiny/slurm/runs.sbatch").find("#SBATCH --array=0-0%2\n"),
            std::string::npos);
  EXPECT_EQ(status_of("status", csv, "train.seed=2"), "ok");
  const auto done = gnssguard(bin, with({"status", manifest}));
  EXPECT_EQ(count(done.output, " done\n"), 10u) << done.output;
}

TEST(SlurmExecutor, CancelEndsTheExperimentsQueuedJobsAndStatusShowsThem) {
  SKIP_WITHOUT_SLURM();
  testing::ScratchDir dir("slurm-cancel");
  const fs::path bin = GNSSGUARD_BIN_DIR;
  const std::string manifest = (kSource / "tests/data/slurm/sweep-tiny.toml").string();
  const std::vector<std::string> where = {"--out", (dir / "runs").string(), "--reports",
                                          (dir / "reports").string()};
  auto with = [&](std::vector<std::string> arguments) {
    arguments.insert(arguments.end(), where.begin(), where.end());
    return arguments;
  };
  const auto submitted = gnssguard(bin, with({"run", manifest, "--executor", "slurm"}));
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  const auto cancelled = gnssguard(bin, with({"cancel", manifest}));
  ASSERT_EQ(cancelled.exit_code, 0) << cancelled.output;
  EXPECT_NE(cancelled.output.find("gnssguard cancel: cancelled "), std::string::npos) << cancelled.output;
  const auto again = gnssguard(bin, with({"cancel", manifest}));
  EXPECT_NE(again.output.find("no job of slurm-tiny is queued or running"), std::string::npos)
      << again.output;
  // A job that was running ends a moment after scancel (squeue shows it completing meanwhile).
  testing::CommandResult status;
  for (int attempt = 0; attempt < 40; ++attempt) {
    status = gnssguard(bin, with({"status", manifest}));
    if (status.output.find("running") == std::string::npos &&
        status.output.find("queued") == std::string::npos)
      break;
    testing::run_command("sleep", {"0.5"});
  }
  EXPECT_EQ(status.output.find("queued"), std::string::npos) << status.output;
  EXPECT_EQ(status.output.find("running"), std::string::npos) << status.output;
  EXPECT_NE(status.output.find("cancelled (job"), std::string::npos) << status.output;
}

}  // namespace
}  // namespace gnssguard
