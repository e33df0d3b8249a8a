// The Slurm client commands gnssguard calls (sbatch, squeue, sacct, scancel), run as child
// processes with their output captured. Nothing here needs Slurm's accounting database: sacct is
// asked only for what the outcome records and squeue do not answer, and may not answer at all.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gnssguard {

struct CapturedOutput {
  int exit_code = 0;
  std::string output;  ///< stdout and stderr together
};

/// Runs `program` (found on PATH) with `arguments`; a DataError when it cannot be started.
CapturedOutput run_captured(const std::string& program, const std::vector<std::string>& arguments);

/// True when `program` is an executable file in a folder of PATH.
bool on_path(const std::string& program);

/// Throws a one-line ConfigError naming `manifest` when sbatch is not on PATH (nothing can be submitted).
void require_sbatch(const std::string& manifest);

/// Submits `script` with `sbatch --parsable`; returns the job id. A refusal is a DataError carrying
/// sbatch's own message.
std::string submit_batch_script(const std::string& script);

/// State of every job and array task of the user's that squeue lists ("123" or "123_4" ->
/// "PENDING", "RUNNING", ...); pending array tasks are listed one by one (squeue -r). A DataError
/// when squeue fails (no controller).
std::map<std::string, std::string> queued_job_states();

/// Slurm's final state of each of `job_ids` ("FAILED", "CANCELLED", "TIMEOUT", ...) from sacct,
/// when accounting answers; empty when it is disabled, absent or fails.
std::map<std::string, std::string> accounted_job_states(const std::vector<std::string>& job_ids);

/// scancel `job_ids`; a DataError with scancel's message when it fails.
void cancel_jobs(const std::vector<std::string>& job_ids);

}  // namespace gnssguard
