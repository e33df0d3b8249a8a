// What `gnssguard run --executor slurm` leaves in runs/<experiment>/slurm/: jobs.tsv, one line per
// submitted job (per task for a job array), appended on every submission so that the newest line of
// a stage is its current job; and the outcome record each batch script writes next to its log when
// it ends (exit code, start and end time). `status`, `--wait` and the sweep table read these, so
// nothing depends on Slurm's accounting database.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gnssguard {

struct JobEntry {
  std::string job_id;  ///< "123", or "123_4" for task 4 of array job 123 (as squeue -r prints it)
  std::string name;    ///< the script's name: a stage, "runs" (the sweep's array) or "sweep-table"
  std::string run_id;  ///< the sweep run of an array task; empty otherwise
  std::vector<std::string> stages;  ///< the stages the job runs, in order
  long long submitted_unix = 0;
  std::filesystem::path script, log, outcome;

  bool covers(const std::string& run, const std::string& stage) const;
};

struct OutcomeRecord {
  std::string job_id;
  std::string run_id;
  std::string stage;  ///< the stage that failed, or the last one run
  int exit_code = 0;
  std::string start, end;  ///< UTC, ISO 8601
  long long start_unix = 0;
};

/// runs/<experiment>/slurm
std::filesystem::path slurm_folder(const std::filesystem::path& run_dir);

/// <folder>/<name>-<job id>.log and .outcome: what the batch script's #SBATCH --output and its
/// outcome line expand to.
std::filesystem::path job_log_path(const std::filesystem::path& folder, const std::string& name,
                                   const std::string& job_id);
std::filesystem::path job_outcome_path(const std::filesystem::path& folder, const std::string& name,
                                       const std::string& job_id);

/// Every line of jobs.tsv in order; none when it does not exist. A malformed line is a DataError.
std::vector<JobEntry> read_job_table(const std::filesystem::path& folder);
/// Appends `entries` to jobs.tsv (writing its header first when new).
void append_job_table(const std::filesystem::path& folder, const std::vector<JobEntry>& entries);

/// The newest entry that runs `stage` for `run` (empty run: a plain or shared stage), if any.
const JobEntry* current_job(const std::vector<JobEntry>& entries, const std::string& run,
                            const std::string& stage);
/// The entries of the newest submission of each (run, stages) job: what is current.
std::vector<JobEntry> current_jobs(const std::vector<JobEntry>& entries);

/// The record `entry`'s job wrote, when it exists and belongs to this submission (a record of an
/// earlier job with the same id, from a restarted cluster, started before it was submitted).
std::optional<OutcomeRecord> read_outcome(const JobEntry& entry);

}  // namespace gnssguard
