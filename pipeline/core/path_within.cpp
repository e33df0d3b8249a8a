// Path containment on weakly canonical paths.
#include "core/path_within.hpp"

#include <iterator>

namespace gnssguard {

bool path_within(const std::filesystem::path& path, const std::filesystem::path& folder) {
  if (path.empty() || folder.empty()) return false;
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path inner = fs::weakly_canonical(fs::absolute(path), error);
  if (error) return false;
  const fs::path outer = fs::weakly_canonical(fs::absolute(folder), error);
  if (error) return false;
  // Compare component by component ("/data2" is not inside "/data"); a trailing '/' is an empty one.
  auto outer_end = outer.end();
  if (outer_end != outer.begin() && std::prev(outer_end)->empty()) --outer_end;
  auto inner_it = inner.begin();
  for (auto it = outer.begin(); it != outer_end; ++it, ++inner_it) {
    if (inner_it == inner.end() || *inner_it != *it) return false;
  }
  return true;
}

}  // namespace gnssguard
