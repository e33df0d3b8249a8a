// Building a stage's context from its command line.
#include "experiment/stage_context.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "experiment/experiment.hpp"

namespace gnssguard {

ManifestSection StageContext::section() const {
  if (!manifest) return ManifestSection::empty(stage, "");
  return manifest->section(stage);
}

const std::filesystem::path& StageContext::input(std::size_t index, const std::string& what) const {
  if (index >= inputs.size()) {
    throw ConfigError("", "--in", fmt::format("missing input {} ({})", index + 1, what));
  }
  return inputs[index];
}

StageContext make_stage_context(const StageArguments& arguments, const std::vector<std::string>& input_names) {
  StageContext context;
  context.stage = arguments.stage;
  context.inputs = arguments.inputs;
  context.output = arguments.output;
  context.data_root = arguments.data_root;
  if (context.inputs.size() != input_names.size()) {
    throw ConfigError("", "--in", fmt::format("gnssguard-{} takes {} input(s) ({}), given {}", arguments.stage,
                                              input_names.size(), fmt::join(input_names, ", "), context.inputs.size()));
  }
  for (std::size_t i = 0; i < context.inputs.size(); ++i) {
    std::error_code error;
    if (!std::filesystem::exists(context.inputs[i], error)) {
      throw DataError(context.inputs[i].string(), "", fmt::format("cannot open {}: no such file or folder", input_names[i]));
    }
  }
  if (context.output.empty()) throw ConfigError("", "--out", "no output given");
  if (!arguments.manifest.empty()) {
    context.manifest = Manifest::load(arguments.manifest);
    context.seed = static_cast<std::uint64_t>(context.manifest->section("experiment").integer("seed", 1, 0));
  }
  if (arguments.seed) context.seed = *arguments.seed;
  context.provenance = expected_provenance(context.stage, context.manifest ? &*context.manifest : nullptr,
                                           context.seed, context.inputs);
  return context;
}

}  // namespace gnssguard
