// Provenance of every output file: which tool, settings and inputs made it. The driver re-runs a
// stage only when the provenance it would write differs from the one its output already holds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/sha256.hpp"

namespace gnssguard {

class Manifest;

struct ProvenanceInput {
  std::string path;    ///< as given on the command line
  std::string sha256;  ///< of the file, or of a folder's fingerprint (see ingest's tree_fingerprint)
};

struct Provenance {
  std::string tool_version;
  std::string git_commit;
  std::string stage;
  std::string settings_text;    ///< the manifest sections the stage read, canonical TOML
  std::string settings_sha256;  ///< of settings_text
  std::uint64_t seed = 0;
  std::vector<ProvenanceInput> inputs;
  std::string created_utc;  ///< ISO 8601; the one attribute excluded from comparisons

  /// Equal in everything that decides the output (not the creation time, not input paths).
  bool same_origin(const Provenance& other) const;
};

/// The provenance a stage run would record: the tool's own version/commit, the settings and the
/// inputs' hashes. Shared by the stages (to write it) and the driver (to compare it).
Provenance make_provenance(const std::string& stage, const std::string& settings_text, std::uint64_t seed,
                           const std::vector<ProvenanceInput>& inputs);

std::string tool_version();
std::string tool_git_commit();

/// SHA-256 of a file's bytes; for a folder, of its content listing (relative path, size and SHA-256
/// of every file below it, core/content_listing.hpp), which reads every byte (docs/reliability.md
/// gives the cost at comma2k19 size); "missing" for a path that does not exist.
std::string fingerprint_input(const std::filesystem::path& path);

/// The settings a stage's output depends on: its own manifest table (canonical TOML), plus the
/// fingerprint of every file that table names.
std::string stage_settings_text(const Manifest* manifest, const std::string& stage);

/// What the stage would record if run now on these inputs (in the order of its input roles).
Provenance expected_provenance(const std::string& stage, const Manifest* manifest, std::uint64_t seed,
                               const std::vector<std::filesystem::path>& inputs);

// Reading and writing it as HDF5 attributes: io/provenance_attributes.hpp.

}  // namespace gnssguard
