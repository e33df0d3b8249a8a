// attack-inject: align.h5 + scenarios -> attacks.h5 (spoofed GNSS tracks with their onsets).
#include <fmt/format.h>

#include "attack/attack_stage.hpp"
#include "core/error.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"

namespace gnssguard {

void check_attack_inject_settings(ManifestSection& section, std::uint64_t) { read_scenarios(section); }

std::string run_attack_inject_stage(const StageArguments& arguments, const CLI::App&) {
  const StageContext context = make_stage_context(arguments);
  const std::vector<ScenarioPlan> plans = read_scenarios(context.section());
  if (plans.empty()) {
    throw ConfigError(context.manifest_source(), "attack-inject.scenario",
                      "no scenario: add [[attack-inject.scenario]] tables");
  }
  // label.h5 may be missing (a run without label): only drawn onsets need it, and they say so.
  std::filesystem::path label = context.optional_input("label");
  std::error_code error;
  if (!label.empty() && !std::filesystem::exists(label, error)) label.clear();
  const std::size_t scenarios = run_attack_inject(context.input("align"), context.output, plans,
                                                  context.provenance, label, context.seed);
  return fmt::format("attack-inject: {} scenarios -> {}", scenarios, context.output.string());
}

}  // namespace gnssguard
