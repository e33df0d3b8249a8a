// evaluate: model.h5 + label.h5 -> evaluate.h5 (errors, baselines, threshold terms, seeds).
#include <fmt/format.h>

#include "core/error.hpp"
#include "evaluate/evaluate_stage.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"

namespace gnssguard {

void check_evaluate_settings(ManifestSection& section, std::uint64_t) {
  EvaluateOptions::from_manifest(section);
}

std::string run_evaluate_stage(const StageArguments& arguments, const CLI::App&) {
  const StageContext context = make_stage_context(arguments);
  const EvaluateOptions options = EvaluateOptions::from_manifest(context.section());
  // run_evaluate prints its per-split lines itself (evaluate/, not this layer).
  // The metrics and the seed retraining do not know their samples' file: their errors name label.h5.
  naming_file(context.input("label").string(), [&] {
    run_evaluate(context.input("model"), context.input("label"), context.output, options, context.provenance);
  });
  return fmt::format("evaluate: -> {}", context.output.string());
}

}  // namespace gnssguard
