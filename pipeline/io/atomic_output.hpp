// The one durability layer: every output (HDF5, .npy, text, KML, the synth tree, report folders) is
// written under `<output>.partial-<pid>` and renamed into place when complete, so a reader sees the
// old output or the whole new one, never a cut-off one. This is the only code that knows the
// partial names. A SIGINT/SIGTERM removes the open partial files (remove_open_temporary_files); a
// SIGKILL leaves them, they never pass the up-to-date check, and the next writer of the same output
// removes them (remove_abandoned_partial_outputs). A writer holds its partial open from creating it
// to committing it, which is how a live writer's partial is told from an abandoned one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace gnssguard {

/// `<output>.partial-<pid of this process>`.
std::filesystem::path partial_output_path(const std::filesystem::path& output);

/// Removes every `<output>.partial-<suffix>` (file or folder) that no writer is writing: the suffix
/// is not a pid, the pid's process is gone, or that process does not hold it open (a reused pid, or
/// another program such as pid 1). A live writer's partial output, and this process's own, are
/// kept, as is one whose process cannot be looked into (another user's, or no /proc).
void remove_abandoned_partial_outputs(const std::filesystem::path& output);

/// How many partial files one process can have open for remove_open_temporary_files(); a stage
/// opens one or two at a time (a writer per output, one .npy file at a time), so this is ample.
inline constexpr std::size_t kMaxOpenTemporaryFiles = 64;

/// Unlinks the partial file of every PartialFile still open in this process. Async-signal-safe
/// (fixed storage, atomics and unlink only): the SIGINT/SIGTERM handler of stage_main calls it, so
/// an interrupted stage leaves no partial file. A partial folder is not removed here (that needs
/// more than unlink); the next writer of its output removes it.
void remove_open_temporary_files() noexcept;

/// The partial file of one output, for a writer that writes the file itself (HDF5, a stream): it
/// names the partial path and registers it for remove_open_temporary_files(), then creates it empty
/// and holds it open until commit() renames it into place; destroyed uncommitted, it removes the
/// partial file. It removes the partial files of killed writers of the same output. Creates no folder.
class PartialFile {
 public:
  explicit PartialFile(std::filesystem::path output);
  ~PartialFile();
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;

  /// Where the writer writes: `<output>.partial-<pid>`.
  const std::filesystem::path& path() const { return partial_path_; }
  const std::filesystem::path& output() const { return output_; }

  /// Renames the finished partial file to the output (atomic on one file system). A failed rename
  /// is a DataError naming the output, and the partial file is removed.
  void commit();

 private:
  std::filesystem::path output_;
  std::filesystem::path partial_path_;
  int registry_slot_ = -1;
  int holder_ = -1;  ///< the partial held open (remove_abandoned_partial_outputs)
  bool committed_ = false;
};

/// The partial folder of one output folder (the synth tree, a report): created empty (after the
/// folders of killed writers are removed) and held open, filled by the caller, put in place by
/// commit(); destroyed uncommitted, it is removed with what it holds.
class PartialFolder {
 public:
  explicit PartialFolder(std::filesystem::path output);
  ~PartialFolder();
  PartialFolder(const PartialFolder&) = delete;
  PartialFolder& operator=(const PartialFolder&) = delete;

  const std::filesystem::path& path() const { return partial_path_; }
  const std::filesystem::path& output() const { return output_; }

  /// Puts the folder at the output: a swap when the output exists (renameat2 RENAME_EXCHANGE, so
  /// readers see the old or the new folder, never neither), a rename otherwise; the old folder is
  /// removed. A failure is a DataError naming the output.
  void commit();

 private:
  std::filesystem::path output_;
  std::filesystem::path partial_path_;
  int holder_ = -1;  ///< the partial folder held open (remove_abandoned_partial_outputs)
  bool committed_ = false;
};

/// Writes `bytes` to `path` through its partial name and a rename. A failed write (also one that
/// only shows when the buffer is flushed at close; nothing is renamed then) or rename is a
/// DataError naming `path` and saying "cannot write <what>". Creates no folder.
void write_bytes_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                            std::string_view what);

/// As write_bytes_atomically for a text, and the folder of `path` is created first.
void write_text_file_atomically(const std::filesystem::path& path, std::string_view text,
                                std::string_view what);

}  // namespace gnssguard
