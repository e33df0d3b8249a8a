// Files a manifest names besides the stages' --in inputs: attack-inject's scenario `route` and
// detect's `[[detect.trace]] file`. How a relative one is found, and how a sweep makes its runs'
// manifests (written elsewhere) still find them.
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace gnssguard {

/// True for the keys whose string value names a file a stage reads (`route`, `file`).
bool names_a_read_file(std::string_view key);

/// Calls `visit(value)` with every string value below `node` whose key names_a_read_file, in
/// tables and arrays at any depth. `Node` is toml::node or const toml::node, and `visit` gets a
/// toml::value<std::string>& of the same constness.
template <typename Node, typename Visit>
void for_each_read_file_value(Node& node, Visit&& visit) {
  if (auto* table = node.as_table()) {
    for (auto&& [key, value] : *table) {
      if (names_a_read_file(key.str()) && value.is_string()) {
        visit(*value.as_string());
      } else {
        for_each_read_file_value(value, visit);
      }
    }
  } else if (auto* array = node.as_array()) {
    for (auto& element : *array) for_each_read_file_value(element, visit);
  }
}

/// A file named in a manifest: as given when absolute or present from the working directory, else
/// from the manifest's folder or its parent (experiments/ sit one below the repository root).
std::filesystem::path resolve_manifest_path(const std::string& text, const std::string& manifest_file);

/// Replaces every relative `route`/`file` value in `root` that resolve_manifest_path finds from
/// `manifest_file` by its absolute path, so that a copy of the manifest written to another folder
/// (a sweep run's manifest.toml) names the same files. Values that name no existing file are kept,
/// so the stage's error names them as the user wrote them.
void make_read_file_paths_absolute(toml::table& root, const std::string& manifest_file);

}  // namespace gnssguard
