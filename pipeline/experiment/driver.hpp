// The `gnssguard run` driver: runs an experiment's stages in order as separate executables,
// skipping each stage whose output's provenance still matches its inputs and settings.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiment/experiment.hpp"

namespace gnssguard {

struct DriverOptions {
  std::filesystem::path manifest;
  ExperimentOverrides overrides;
  std::string from_stage;   ///< run from this stage on (earlier outputs must exist)
  std::string until_stage;  ///< stop after this stage
  bool force = false;       ///< re-run even up-to-date stages
  bool dry_run = false;     ///< print the plan and what would run, run nothing
  int threads = 2;
  std::filesystem::path bin_dir;  ///< where gnssguard-<stage> executables are
};

struct StageOutcome {
  std::string stage;
  bool skipped = false;  ///< up to date
  double seconds = 0.0;
};

/// Runs the experiment; a failing stage stops it with a DataError/ConfigError-like message naming the
/// stage and its exit code (the stage itself has printed the reason).
std::vector<StageOutcome> run_experiment(const DriverOptions& options);

/// Runs `program` with `arguments`, inheriting stdout/stderr; returns its exit code (128+signal if killed).
int run_program(const std::filesystem::path& program, const std::vector<std::string>& arguments);

/// The folder holding the running executable (to find sibling stage executables).
std::filesystem::path executable_dir();

}  // namespace gnssguard
