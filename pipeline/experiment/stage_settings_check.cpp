// The sweep's pre-check: each stage's table read by the option parser of its registry command.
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

}  // namespace gnssguard
