// `gnssguard run MANIFEST --executor slurm`: the stages the local driver would run (those whose
// output is not up to date, and those reading a stage that runs), as Slurm batch jobs instead of
// child processes. A plain experiment is one job per stage, chained with afterok on the stages it
// reads. A sweep is its shared stages as single jobs, its runs as one job array (task k runs run
// k's per-run stages in order), and the table as a last job after the array whatever its outcome
// (afterany), so failed runs appear in sweep.csv as failed. Scripts, logs, outcome records and
// jobs.tsv go to runs/<experiment>/slurm/ (experiment/job_table.hpp).
#pragma once

#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "experiment/driver.hpp"
#include "experiment/job_table.hpp"
#include "experiment/run_failed.hpp"
#include "experiment/slurm_commands.hpp"
#include "experiment/sweep.hpp"

namespace gnssguard {

/// Plans, writes the batch scripts, submits them and appends jobs.tsv; with options.wait, then waits
/// (wait_for_jobs). Refuses (ConfigError) while jobs of the experiment's last submission are still
/// queued or running. With nothing to run it submits nothing (a sweep's table is written directly).
void submit_to_slurm(const DriverOptions& options, const Manifest& manifest);

struct JobsEnded {
  std::size_t failed = 0;
  int exit_code =
      0;  ///< the first failed job's (1 for one that ended without an outcome record); 0 when none failed
};

/// Polls squeue until none of `entries` is queued or running, printing "jobs done / total" as it
/// changes; then prints each failed job with its log.
JobsEnded wait_for_jobs(const std::vector<JobEntry>& entries);

/// What one job ended as.
struct JobOutcome {
  /// "ok", "failed at STAGE (exit N)", an sacct state, or "ended without an outcome record (...)".
  std::string text;
  bool failed = true;  ///< anything but "ok" (or sacct's COMPLETED)
  int exit_code = 1;   ///< the failed stage's; 1 without an outcome record; 0 when not failed
};

/// What `entry` ended as, from its outcome record, else sacct's state in `accounted` when it answers.
JobOutcome job_outcome(const JobEntry& entry, const std::map<std::string, std::string>& accounted);

/// --table-only (the sweep's last job): sweep.csv and sweep.h5 from the runs' current outputs; a run
/// that is not done is "failed" with its stage and exit code when its job's outcome record says so,
/// else "not_run".
void write_sweep_table_from_records(const DriverOptions& options, const Manifest& manifest,
                                    const SweepSpec& spec);

/// `gnssguard status MANIFEST`: each stage (each run's stages for a sweep) done, queued, running,
/// failed (with its log), cancelled or not submitted. Returns the exit code (0).
int print_experiment_status(const DriverOptions& options);

/// `gnssguard cancel MANIFEST`: scancel the experiment's jobs that are still queued or running.
int cancel_experiment(const DriverOptions& options);

}  // namespace gnssguard
