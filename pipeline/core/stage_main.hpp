// The shared main() of every stage executable: common arguments, the manifest, OpenMP threads, and
// the one place where an exception becomes one line on stderr and an exit code.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gnssguard {

/// Exit codes of every gnssguard executable.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      ///< unexpected failure (a bug, out of memory)
  kExitConfigError = 2,  ///< bad manifest or command line
  kExitDataError = 3,    ///< bad input file or dataset
  kExitNumericError = 4,
  kExitInterrupted = 130,
};

/// Arguments every stage accepts (docs/design.md, "Contracts").
struct StageArguments {
  std::string stage;                          ///< e.g. "align"
  std::filesystem::path manifest;             ///< --manifest; empty: all defaults
  std::vector<std::filesystem::path> inputs;  ///< --in, repeatable, in the order the stage documents
  std::filesystem::path output;               ///< --out
  int threads = 2;                            ///< --threads (OpenMP), 1..2 by default policy
  std::optional<std::uint64_t> seed;          ///< --seed; overrides [experiment].seed
  std::filesystem::path data_root;            ///< --data-root; else GNSSGUARD_DATA; else the manifest
};

/// Builds the CLI (common options plus the stage's own, added by `add_options`), parses argv, sets
/// the OpenMP thread count, runs `run`, and maps exceptions to one stderr line and an ExitCode.
int stage_main(const std::string& stage, const std::string& description, int argc, char** argv,
               const std::function<void(CLI::App&)>& add_options,
               const std::function<void(const StageArguments&)>& run);

/// The one-line message and exit code for the exception currently being handled (inside catch).
int report_current_exception(const std::string& program);

}  // namespace gnssguard
