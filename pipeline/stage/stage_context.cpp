// Building a stage's context from its command line.
#include "stage/stage_context.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/path_within.hpp"
#include "stage/stage_registry.hpp"

namespace gnssguard {

ManifestSection StageContext::section() const {
  if (!manifest) return ManifestSection::empty(stage, "");
  return manifest->section(stage);
}

const std::filesystem::path& StageContext::input(const std::string& role) const {
  const auto it = inputs.find(role);
  if (it == inputs.end()) throw ConfigError("", "--" + role, "missing input");
  return it->second;
}

std::filesystem::path StageContext::optional_input(const std::string& role) const {
  const auto it = inputs.find(role);
  return it == inputs.end() ? std::filesystem::path() : it->second;
}

std::string StageContext::manifest_source() const { return manifest ? manifest->source() : ""; }

StageContext make_stage_context(const StageArguments& arguments,
                                const std::vector<std::filesystem::path>& also_fingerprinted) {
  const StageRow& row = stage_row(arguments.stage);
  StageContext context;
  context.stage = arguments.stage;
  context.inputs = arguments.inputs;
  context.output = arguments.output;
  context.data_root = arguments.data_root;
  std::vector<std::filesystem::path> fingerprinted;
  for (const InputRole& role : row.inputs) {
    const auto it = context.inputs.find(role.role);
    if (it == context.inputs.end()) continue;
    std::error_code error;
    if (!role.may_be_missing && !std::filesystem::exists(it->second, error)) {
      throw DataError(
          it->second.string(), "",
          fmt::format("cannot open {} (--{}): no such file or folder", role.file_name, role.role));
    }
    // Fingerprinting reads the whole input: a device or pipe (/dev/zero) would never end.
    const std::filesystem::file_status status = std::filesystem::status(it->second, error);
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
        !std::filesystem::is_directory(status)) {
      throw DataError(it->second.string(), "",
                      fmt::format("cannot open {} (--{}): not a regular file or folder (a device or pipe)",
                                  role.file_name, role.role));
    }
    fingerprinted.push_back(it->second);
  }
  for (const std::filesystem::path& path : also_fingerprinted) {
    std::error_code error;
    if (!std::filesystem::exists(path, error))
      throw DataError(path.string(), "", "cannot open: no such file or folder");
    fingerprinted.push_back(path);
  }
  if (context.output.empty()) throw ConfigError("", "--out", "no output given");
  // Writing over an input destroys it; writing inside a data folder changes the folder's fingerprint,
  // so the output could never be up to date.
  for (const auto& [role, path] : context.inputs) {
    if (path_within(context.output, path)) {
      throw ConfigError(context.output.string(), "--out",
                        fmt::format("is {} the input --{} ({}); give an output outside the inputs",
                                    std::filesystem::is_directory(path) ? "inside" : "the same file as", role,
                                    path.string()));
    }
  }
  if (!arguments.manifest.empty()) {
    context.manifest = Manifest::load(arguments.manifest);
    context.seed = static_cast<std::uint64_t>(context.manifest->section("experiment").integer("seed", 1, 0));
  }
  if (arguments.seed) context.seed = *arguments.seed;
  context.provenance = expected_provenance(context.stage, context.manifest ? &*context.manifest : nullptr,
                                           context.seed, fingerprinted);
  return context;
}

}  // namespace gnssguard
