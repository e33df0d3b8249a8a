// Which stages of a sweep run once, shared by all runs, and which run per run. A stage is shared
// when its manifest table and seed are the same in every run and it reads only shared outputs; its
// output then stays in runs/<experiment>/ and every run reads it from there. So a sweep over train.*
// runs synth/ingest/align/label/attack-inject once, and a sweep over detect.* also shares train and
// evaluate. The decision uses the same settings text the provenance hashes, not the axis names.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "experiment/experiment.hpp"

namespace gnssguard {

/// What one run would pass to a stage: its manifest and seed.
struct RunStageSettings {
  const Manifest* manifest = nullptr;
  std::uint64_t seed = 1;
};

/// The stages of `settings.stages` whose output differs between runs (see the file comment).
std::set<std::string> per_run_stages(const ExperimentSettings& settings,
                                     const std::vector<RunStageSettings>& runs);

}  // namespace gnssguard
