// Whether one path lies inside (or is) another, compared after resolving "..", symlinks and
// relative parts, for the checks that keep an output from landing on or inside its own input.
#pragma once

#include <filesystem>

namespace gnssguard {

/// True when `path` is `folder` or lies below it (both made weakly canonical first; an empty path
/// is never within anything).
bool path_within(const std::filesystem::path& path, const std::filesystem::path& folder);

}  // namespace gnssguard
