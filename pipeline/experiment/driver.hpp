// The `gnssguard run` driver: runs an experiment's stages in order as separate executables,
// skipping each stage whose output's provenance still matches its inputs and settings. A manifest
// with [sweep] runs as a sweep (experiment/sweep_driver.hpp).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "experiment/experiment.hpp"
#include "experiment/run_failed.hpp"
#include "experiment/slurm_settings.hpp"

namespace gnssguard {

/// Where the stages run: `gnssguard run --executor local|slurm`.
enum class Executor {
  local,  ///< child processes, one stage after another
  slurm,  ///< batch jobs (experiment/slurm_executor.hpp)
};

/// The executors by their --executor name, the one table the option is parsed with.
const std::map<std::string, Executor>& executor_names();

struct DriverOptions {
  std::filesystem::path manifest;
  ExperimentOverrides overrides;
  std::string from_stage;   ///< run from this stage on (earlier outputs must exist)
  std::string until_stage;  ///< stop after this stage
  bool force = false;       ///< re-run even up-to-date stages
  bool dry_run = false;     ///< print the plan and what would run, run nothing
  int threads = 2;
  std::filesystem::path bin_dir;  ///< where gnssguard-<stage> executables are
  Executor executor = Executor::local;
  SlurmOverrides slurm;     ///< --slurm-* and --max-parallel, over [experiment.slurm]
  bool wait = false;        ///< slurm: block until the jobs end, print progress, fail on a failed job
  bool table_only = false;  ///< sweep: only write sweep.csv/.h5 from the runs' outputs (the Slurm table job)
  bool wait_lock = false;   ///< another run holds the experiment folder: wait for it instead of refusing
};

struct StageOutcome {
  std::string stage;
  std::string run_id;    ///< the sweep run; empty for a plain experiment and for a sweep's shared stages
  bool skipped = false;  ///< up to date
  double seconds = 0.0;
};

/// Runs the experiment (or, with [sweep], every run of the sweep); a failing stage stops it with
/// StageFailed, naming the stage and carrying its exit code (the stage itself has printed the reason).
/// With Executor::slurm it submits the same stages as jobs instead (and with options.wait
/// waits for them); with options.table_only it writes a sweep's table and runs nothing.
std::vector<StageOutcome> run_experiment(const DriverOptions& options);

/// Positions in `stages` of --from and --until (first and last stage when not given).
std::pair<std::size_t, std::size_t> stage_window(const std::vector<std::string>& stages,
                                                 const DriverOptions& options);

/// Runs one stage with `manifest_path` unless it is up to date (or options.force is set), printing
/// "<tag>: up to date | running | done in s | would run ..."; a failing stage throws StageFailed.
StageOutcome run_stage(const StagePlan& plan, const Manifest& manifest,
                       const std::filesystem::path& manifest_path, std::uint64_t seed,
                       const DriverOptions& options, const std::string& tag);

/// How a stage program ended.
struct ProgramExit {
  int exit_code = 0;         ///< its own, or 128 + signal if killed
  int forwarded_signal = 0;  ///< SIGINT or SIGTERM the driver received and passed on to it, else 0
};

/// Runs `program` with `arguments`, inheriting stdout/stderr and the process group, and waits for
/// it. SIGINT and SIGTERM to the driver meanwhile are passed on to it (and recorded), so the stage
/// never outlives the driver. A waitpid failure other than EINTR is a DataError.
ProgramExit run_program(const std::filesystem::path& program, const std::vector<std::string>& arguments);

/// The folder holding the running executable (to find sibling stage executables).
std::filesystem::path executable_dir();

}  // namespace gnssguard
