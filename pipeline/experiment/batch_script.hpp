// The batch scripts of `gnssguard run --executor slurm`: one per job, readable, holding the stage
// command lines the local driver would run (stage_command_line) and the job's #SBATCH resources and
// dependencies, and recording its own outcome next to its log when it ends.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "experiment/slurm_settings.hpp"

namespace gnssguard {

/// One command of a job: a stage executable (or the driver, for the sweep table) and its arguments.
struct JobStep {
  std::string stage;
  std::filesystem::path program;
  std::vector<std::string> arguments;
};

/// What one job (or one task of an array) runs: its steps in order, stopping at the first failure.
struct JobTask {
  std::string run_id;  ///< the sweep run; empty for a plain or shared stage
  std::vector<JobStep> steps;
};

struct BatchJob {
  std::string name;            ///< file names: <name>.sbatch, <name>-<job id>.log / .outcome
  std::string description;     ///< first comment line, e.g. "stage align of experiment paper"
  std::vector<JobTask> tasks;  ///< one for a single job; task k of an array is tasks[k]
  bool array = false;
  std::vector<std::string> after_ok;   ///< job ids that must end successfully first
  std::vector<std::string> after_any;  ///< job ids that must end, whatever their outcome
};

/// The whole script text: #SBATCH lines (job name, --output into `folder`, --chdir `work_dir`,
/// resources, --array=0-N[%max_parallel], dependencies with --kill-on-invalid-dep so that a job whose
/// predecessor failed ends instead of pending forever), then the task's steps, then the outcome record.
std::string batch_script_text(const BatchJob& job, const SlurmSettings& slurm, const std::string& experiment,
                              const std::filesystem::path& folder, const std::filesystem::path& work_dir);

/// `text` quoted for bash (single quotes unless it is plainly safe).
std::string shell_quoted(const std::string& text);

}  // namespace gnssguard
