// The provenance every output file carries, and the fingerprints of the inputs it records.
#include "core/provenance.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>

#include "core/content_listing.hpp"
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

std::string fingerprint_input(const std::filesystem::path& path) {
  std::error_code error;
  // By content, not mtime: an edit that keeps size and modification time must still count.
  if (std::filesystem::is_directory(path, error)) return sha256_hex(content_listing(path));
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
