// The provenance every output file carries, and the fingerprints of the inputs it records.
#include "core/provenance.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "core/manifest_paths.hpp"

namespace gnssguard {
namespace {

std::string utc_now_iso8601() {
  const auto now = std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now());
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", now);
}

}  // namespace

std::string tool_version() { return GNSSGUARD_VERSION; }
std::string tool_git_commit() { return GNSSGUARD_GIT_COMMIT; }

bool Provenance::same_origin(const Provenance& other) const {
  if (tool_version != other.tool_version || git_commit != other.git_commit || stage != other.stage ||
      settings_sha256 != other.settings_sha256 || seed != other.seed ||
      inputs.size() != other.inputs.size()) {
    return false;
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i].sha256 != other.inputs[i].sha256) return false;
  }
  return true;
}

Provenance make_provenance(const std::string& stage, const std::string& settings_text, std::uint64_t seed,
                           const std::vector<ProvenanceInput>& inputs) {
  Provenance provenance;
  provenance.tool_version = tool_version();
  provenance.git_commit = tool_git_commit();
  provenance.stage = stage;
  provenance.settings_text = settings_text;
  provenance.settings_sha256 = sha256_hex(settings_text);
  provenance.seed = seed;
  provenance.inputs = inputs;
  provenance.created_utc = utc_now_iso8601();
  return provenance;
}

namespace {

// One folder at a time, its entries sorted by name, so memory stays at the largest folder's listing
// however many segments lie below (a whole listing of comma2k19 is 40 000 files). Paths are hashed
// relative to the root, built up on the way down (std::filesystem::relative would canonicalise
// both paths, with system calls, for every file).
void hash_folder_listing(const std::filesystem::path& folder, const std::filesystem::path& relative_folder,
                         Sha256& hash) {
  std::error_code error;
  std::vector<std::filesystem::directory_entry> entries;
  for (auto it = std::filesystem::directory_iterator(folder, error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    entries.push_back(*it);
  }
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
  for (const auto& entry : entries) {
    const std::filesystem::path relative_path = relative_folder / entry.path().filename();
    if (entry.is_directory(error) && !entry.is_symlink(error)) {  // as before: no loops through links
      hash_folder_listing(entry.path(), relative_path, hash);
    } else if (entry.is_regular_file(error)) {
      const auto modified = std::filesystem::last_write_time(entry.path(), error).time_since_epoch();
      hash.update(fmt::format("{}\t{}\t{}\n", relative_path.string(), entry.file_size(error),
                              std::chrono::duration_cast<std::chrono::nanoseconds>(modified).count()));
    }
  }
}

}  // namespace

std::string fingerprint_input(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    Sha256 hash;
    hash_folder_listing(path, {}, hash);
    return hash.hex();
  }
  if (!std::filesystem::exists(path, error)) return "missing";
  return sha256_file(path);
}

std::string stage_settings_text(const Manifest* manifest, const std::string& stage) {
  if (!manifest) return {};
  std::string text = manifest->section(stage).canonical_text();
  // A route or trace file's contents are settings too: editing one must re-run the stage that reads it.
  if (const toml::node* table = manifest->root().get(stage)) {
    for_each_read_file_value(*table, [&](const toml::value<std::string>& value) {
      const std::filesystem::path file = resolve_manifest_path(value.get(), manifest->source());
      text += fmt::format("\n# reads {} sha256 {}", file.string(), fingerprint_input(file));
    });
  }
  return text;
}

Provenance expected_provenance(const std::string& stage, const Manifest* manifest, std::uint64_t seed,
                               const std::vector<std::filesystem::path>& inputs) {
  std::vector<ProvenanceInput> recorded;
  for (const auto& input : inputs) recorded.push_back({input.string(), fingerprint_input(input)});
  return make_provenance(stage, stage_settings_text(manifest, stage), seed, recorded);
}

}  // namespace gnssguard
