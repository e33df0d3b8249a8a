// What a stage's run function needs after argument parsing: the manifest, the seed, its inputs by
// role and its output, and the provenance it must record. Built once, so no stage reads TOML or
// hashes inputs itself.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "stage/stage_main.hpp"

namespace gnssguard {

struct StageContext {
  std::string stage;
  std::optional<Manifest> manifest;
  std::uint64_t seed = 1;
  std::map<std::string, std::filesystem::path> inputs;  ///< by role, the given ones
  std::filesystem::path output;
  std::filesystem::path data_root;
  Provenance provenance;

  /// This stage's manifest table (empty when there is no manifest or no such table).
  ManifestSection section() const;
  /// The input of `role`; a ConfigError naming --<role> when it was not given.
  const std::filesystem::path& input(const std::string& role) const;
  /// The input of `role`, or an empty path when it was not given (an optional role).
  std::filesystem::path optional_input(const std::string& role) const;
  /// The manifest's file name, for messages ("" without one).
  std::string manifest_source() const;
};

/// Checks that every given input exists (unless its role may be missing) and that --out is given,
/// loads the manifest and computes the provenance over the inputs in role order, followed by
/// `also_fingerprinted` (files a stage reads besides its roles, such as detect's --trace).
StageContext make_stage_context(const StageArguments& arguments,
                                const std::vector<std::filesystem::path>& also_fingerprinted = {});

}  // namespace gnssguard
