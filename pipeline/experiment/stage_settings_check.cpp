// The pre-check of runs and sweeps: each stage's table read by the option parser of its registry command.
#include "experiment/stage_settings_check.hpp"

#include "core/error.hpp"
#include "stage/stage_commands.hpp"

namespace gnssguard {

void check_stage_settings(const Manifest& manifest, const std::string& stage, std::uint64_t seed) {
  for (const StageCommand& command : stage_commands()) {
    if (command.stage != stage) continue;
    ManifestSection section = manifest.section(stage);
    return command.check_settings(section, seed);
  }
  throw ConfigError(manifest.source(), stage, "not a stage");
}

void check_experiment_settings(const Manifest& manifest, const ExperimentSettings& settings) {
  for (const std::string& stage : settings.stages) check_stage_settings(manifest, stage, settings.seed);
}

}  // namespace gnssguard
