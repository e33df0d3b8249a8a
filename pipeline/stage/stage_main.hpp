// The shared main() of every stage executable: the command line built from the stage's registry
// row (common options, one --<role> per input, the stage's own options), the OpenMP thread count,
// and the one place where an exception becomes one line on stderr and an exit code.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "core/exit_code.hpp"

namespace gnssguard {

/// Arguments every stage accepts (docs/design.md, "Contracts").
struct StageArguments {
  std::string stage;                                    ///< e.g. "align"
  std::filesystem::path manifest;                       ///< --manifest; empty: all defaults
  std::map<std::string, std::filesystem::path> inputs;  ///< --<role> PATH, by role; only the given ones
  std::filesystem::path output;                         ///< --out
  int threads = 2;                                      ///< --threads (OpenMP)
  std::optional<std::uint64_t> seed;                    ///< --seed; overrides [experiment].seed
  std::filesystem::path data_root;  ///< --data-root; else GNSSGUARD_DATA; else the manifest
};

/// Runs stage `stage` (a registry row) on argv: parses it (an unknown option, or a missing required
/// input role, is one line and kExitConfigError), runs the stage and prints its summary line.
int stage_main(const std::string& stage, int argc, char** argv);

/// The one-line message and exit code for the exception currently being handled (inside catch).
int report_current_exception(const std::string& program);

}  // namespace gnssguard
