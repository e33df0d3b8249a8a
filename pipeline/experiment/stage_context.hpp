// What a stage's main needs after argument parsing: the manifest, the seed, its inputs and output,
// and the provenance it must record. Built once, so no stage reads TOML or hashes inputs itself.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "core/stage_main.hpp"

namespace gnssguard {

struct StageContext {
  std::string stage;
  std::optional<Manifest> manifest;
  std::uint64_t seed = 1;
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output;
  std::filesystem::path data_root;
  Provenance provenance;

  /// This stage's manifest table (empty when there is no manifest or no such table).
  ManifestSection section() const;
  /// The input at `index`, described as `what` in the error when it was not given.
  const std::filesystem::path& input(std::size_t index, const std::string& what) const;
};

/// Checks the number of --in arguments (`input_names` says what each one is) and that --out is
/// given, loads the manifest and computes the provenance.
StageContext make_stage_context(const StageArguments& arguments, const std::vector<std::string>& input_names);

}  // namespace gnssguard
