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

void make_read_file_paths_absolute(toml::table& root, const std::string& manifest_file) {
  for_each_read_file_value(root, [&](toml::value<std::string>& value) {
    const fs::path resolved = resolve_manifest_path(value.get(), manifest_file);
    std::error_code error;
    if (fs::path(value.get()).is_relative() && fs::exists(resolved, error)) {
      value = fs::absolute(resolved, error).lexically_normal().string();
    }
  });
}

}  // namespace gnssguard
