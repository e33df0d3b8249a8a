// Outputs are written under `<output>.partial-<pid>` and renamed into place when complete. A killed
// writer (SIGKILL, power loss) leaves its partial file or folder behind; it never passes the
// up-to-date check, but it takes disk space.
#pragma once

#include <filesystem>
#include <string_view>

namespace gnssguard {

/// `<output>.partial-<pid of this process>`.
std::filesystem::path partial_output_path(const std::filesystem::path& output);

/// Removes every `<output>.partial-<pid>` (file or folder) whose process is gone. A live writer's
/// partial output, and this process's own, are kept.
void remove_abandoned_partial_outputs(const std::filesystem::path& output);

/// Writes `text` to `path` through its partial name and a rename, so a reader sees the old file or
/// the whole new one; the folder is created. A failed write (nothing is renamed then) or rename is
/// a DataError naming `path` and saying "cannot write <what>".
void write_text_file_atomically(const std::filesystem::path& path, std::string_view text, std::string_view what);

}  // namespace gnssguard
