#include "core/manifest_paths.hpp"

namespace gnssguard {

namespace fs = std::filesystem;

bool names_a_read_file(std::string_view key) { return key == "route" || key == "file"; }

fs::path resolve_manifest_path(const std::string& text, const std::string& manifest_file) {
  const fs::path path(text);
  std::error_code error;
  if (path.is_absolute() || fs::exists(path, error)) return path;
  const fs::path manifest_dir = fs::path(manifest_file).parent_path();
  for (const fs::path& base : {manifest_dir, manifest_dir.parent_path()}) {
    if (fs::exists(base / path, error)) return base / path;
  }
  return path;  // the reader names it in its error
}

namespace {

void make_absolute_in(toml::node& node, const std::string& manifest_file) {
  if (toml::table* table = node.as_table()) {
    for (auto&& [key, value] : *table) {
      if (names_a_read_file(key.str()) && value.is_string()) {
        const std::string text = *value.value<std::string>();
        const fs::path resolved = resolve_manifest_path(text, manifest_file);
        std::error_code error;
        if (fs::path(text).is_relative() && fs::exists(resolved, error)) {
          *value.as_string() = fs::absolute(resolved, error).lexically_normal().string();
        }
      } else {
        make_absolute_in(value, manifest_file);
      }
    }
  } else if (toml::array* array = node.as_array()) {
    for (toml::node& element : *array) make_absolute_in(element, manifest_file);
  }
}

}  // namespace

void make_read_file_paths_absolute(toml::table& root, const std::string& manifest_file) {
  make_absolute_in(root, manifest_file);
}

}  // namespace gnssguard
