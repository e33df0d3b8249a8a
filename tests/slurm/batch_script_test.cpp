// The parts of the Slurm executor that need no cluster: [experiment.slurm] and the command line
// over it, the batch script's #SBATCH lines and steps, and jobs.tsv with the outcome records.
#include "experiment/batch_script.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "experiment/experiment.hpp"
#include "experiment/job_table.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

TEST(SlurmSettings, ExperimentSlurmTableIsReadAndEachCommandLineValueWins) {
  const Manifest manifest = Manifest::parse(
      "[experiment]\nname = \"x\"\nstages = [\"ingest\"]\n\n[experiment.slurm]\n"
      "partition = \"short\"\ntime = \"0:10:00\"\ncpus = 4\nmem = \"2G\"\nmax_parallel = 3\n",
      "x.toml");
  const ExperimentSettings settings = read_experiment(manifest, {});
  EXPECT_EQ(settings.slurm.partition, "short");
  EXPECT_EQ(settings.slurm.cpus, 4);
  SlurmOverrides overrides;
  overrides.partition = "long";
  overrides.max_parallel = 8;
  const SlurmSettings merged = apply_overrides(settings.slurm, overrides);
  EXPECT_EQ(merged.partition, "long");
  EXPECT_EQ(merged.time, "0:10:00");
  EXPECT_EQ(merged.mem, "2G");
  EXPECT_EQ(merged.max_parallel, 8);
}

TEST(SlurmSettings, UnknownKeyInExperimentSlurmIsAConfigErrorNamingIt) {
  const Manifest manifest = Manifest::parse(
      "[experiment]\nstages = [\"ingest\"]\n\n[experiment.slurm]\nqueue = \"short\"\n", "x.toml");
  try {
    read_experiment(manifest, {});
    FAIL() << "an unknown key must be an error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("experiment.slurm.queue"), std::string::npos) << error.what();
  }
}

TEST(BatchScript, ArrayScriptHasArrayDependencyAndEachRunsStagesInOrder) {
  BatchJob job{"runs", "test", {}, true, {"12", "13"}, {}};
  job.tasks.push_back({"a=1",
                       {{"train", "/bin/gnssguard-train", {"--manifest", "runs/x/a=1/manifest.toml"}},
                        {"evaluate", "/bin/gnssguard-evaluate", {"--out", "it's here"}}}});
  job.tasks.push_back({"a=2", {{"train", "/bin/gnssguard-train", {"--seed", "2"}}}});
  SlurmSettings slurm;
  slurm.max_parallel = 4;
  slurm.partition = "short";
  const std::string text = batch_script_text(job, slurm, "x", "/runs/x/slurm", "/work");
  EXPECT_NE(text.find("#SBATCH --array=0-1%4\n"), std::string::npos) << text;
  EXPECT_NE(text.find("#SBATCH --dependency=afterok:12:13\n#SBATCH --kill-on-invalid-dep=yes\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("#SBATCH --partition=short\n"), std::string::npos) << text;
  EXPECT_NE(text.find("#SBATCH --output=/runs/x/slurm/runs-%A_%a.log\n"), std::string::npos) << text;
  EXPECT_NE(text.find("step train /bin/gnssguard-train --manifest runs/x/a=1/manifest.toml &&\n"
                      "    step evaluate /bin/gnssguard-evaluate --out 'it'\\''s here'\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  1) run_id=a=2\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("--time"), std::string::npos) << "no time limit unless one is given";
}

TEST(BatchScript, TheScriptRecordsItsOwnOutcomeAndExitsWithTheFailingStagesCode) {
  testing::ScratchDir dir("batch-script");
  BatchJob job{"ingest",
               "test",
               {{"", {{"ingest", "/bin/sh", {"-c", "exit 0"}}, {"align", "/bin/sh", {"-c", "exit 3"}}}}},
               false,
               {},
               {}};
  const fs::path script = dir / "ingest.sbatch";
  std::ofstream(script) << batch_script_text(job, SlurmSettings{}, "x", dir.path(), dir.path());
  const auto result = testing::run_command("env", {"SLURM_JOB_ID=77", "bash", script.string()});
  EXPECT_EQ(result.exit_code, 3) << result.output;
  const JobEntry entry{"77",
                       "ingest",
                       "",
                       {"ingest", "align"},
                       0,
                       script,
                       job_log_path(dir.path(), "ingest", "77"),
                       job_outcome_path(dir.path(), "ingest", "77")};
  const std::optional<OutcomeRecord> record = read_outcome(entry);
  ASSERT_TRUE(record.has_value()) << result.output;
  EXPECT_EQ(record->stage, "align");
  EXPECT_EQ(record->exit_code, 3);
  EXPECT_FALSE(record->start.empty());
  append_job_table(dir.path(), {entry});
  const std::vector<JobEntry> read = read_job_table(dir.path());
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].stages, (std::vector<std::string>{"ingest", "align"}));
  EXPECT_EQ(read[0].outcome, entry.outcome);
}

}  // namespace
}  // namespace gnssguard
