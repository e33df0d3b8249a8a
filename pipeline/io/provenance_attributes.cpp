// The provenance as attributes of an HDF5 file's root group ("/").
#include "io/provenance_attributes.hpp"

#include "core/error.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"

namespace gnssguard {

void write_provenance(Hdf5Writer& writer, const Provenance& provenance) {
  writer.set_attribute("/", "gnssguard_version", provenance.tool_version);
  writer.set_attribute("/", "git_commit", provenance.git_commit);
  writer.set_attribute("/", "stage", provenance.stage);
  writer.set_attribute("/", "settings", provenance.settings_text);
  writer.set_attribute("/", "settings_sha256", provenance.settings_sha256);
  writer.set_attribute("/", "seed", static_cast<std::int64_t>(provenance.seed));
  std::vector<std::string> paths;
  std::vector<std::string> hashes;
  for (const auto& input : provenance.inputs) {
    paths.push_back(input.path);
    hashes.push_back(input.sha256);
  }
  writer.set_attribute("/", "input_paths", paths);
  writer.set_attribute("/", "input_sha256", hashes);
  writer.set_attribute("/", "created_utc", provenance.created_utc);
}

Provenance read_provenance(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  Provenance provenance;
  if (!reader.optional_string_attribute("/", "stage")) {
    throw DataError(path.string(), "/", "no provenance attributes: not written by gnssguard");
  }
  provenance.tool_version = reader.string_attribute("/", "gnssguard_version");
  provenance.git_commit = reader.string_attribute("/", "git_commit");
  provenance.stage = reader.string_attribute("/", "stage");
  provenance.settings_text = reader.string_attribute("/", "settings");
  provenance.settings_sha256 = reader.string_attribute("/", "settings_sha256");
  provenance.seed = static_cast<std::uint64_t>(reader.integer_attribute("/", "seed"));
  const auto paths = reader.strings_attribute("/", "input_paths");
  const auto hashes = reader.strings_attribute("/", "input_sha256");
  for (std::size_t i = 0; i < paths.size() && i < hashes.size(); ++i)
    provenance.inputs.push_back({paths[i], hashes[i]});
  provenance.created_utc = reader.string_attribute("/", "created_utc");
  return provenance;
}

}  // namespace gnssguard
