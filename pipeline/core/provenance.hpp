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

class Hdf5Writer;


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

/// Writes the provenance as attributes of the root group ("/").
void write_provenance(Hdf5Writer& writer, const Provenance& provenance);
/// Reads it back; a file without provenance is a DataError (it was not written by gnssguard).
Provenance read_provenance(const std::filesystem::path& path);

}  // namespace gnssguard
