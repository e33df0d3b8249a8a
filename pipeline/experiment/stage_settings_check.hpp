// Checking a manifest's stage tables without running the stages: each table is read by the same
// from_manifest the stage executable uses (its registry row's check_settings), so a run or a sweep
// rejects a bad setting before anything runs, with exactly the stage's own message (unknown key,
// wrong type, out of range).
#pragma once

#include <cstdint>
#include <string>

#include "core/manifest.hpp"
#include "experiment/experiment.hpp"

namespace gnssguard {

/// Reads `stage`'s table of `manifest` with the stage's own option parser; throws its ConfigError.
void check_stage_settings(const Manifest& manifest, const std::string& stage, std::uint64_t seed);

/// Reads the table of every stage the experiment runs (settings.stages, not only a --from/--until
/// window), so that a bad [detect] key stops `gnssguard run` before synth has run.
void check_experiment_settings(const Manifest& manifest, const ExperimentSettings& settings);

}  // namespace gnssguard
