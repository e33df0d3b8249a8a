// The pre-check of runs and sweeps: each stage's table read by the option parser of its registry row.
#include "experiment/stage_settings_check.hpp"

#include "stage/stage_registry.hpp"

namespace gnssguard {

void check_stage_settings(const Manifest& manifest, const std::string& stage, std::uint64_t seed) {
  const StageRow& row = stage_row(stage, manifest.source());
  ManifestSection section = manifest.section(stage);
  row.check_settings(section, seed);
}

void check_experiment_settings(const Manifest& manifest, const ExperimentSettings& settings) {
  for (const std::string& stage : settings.stages) check_stage_settings(manifest, stage, settings.seed);
}

}  // namespace gnssguard
