// Partial names, the signal-safe registry of open partial files, and the commits of files, byte
// buffers, texts and folders.
#include "io/atomic_output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>  // renameat2 (glibc)
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>

#include "core/error.hpp"

namespace gnssguard {
namespace {

// The partial paths of the open PartialFiles, for remove_open_temporary_files() in a signal
// handler: fixed storage, a slot is claimed (kClaimed) before its path is copied and read only when
// kOpen.
enum SlotState : int { kFree, kClaimed, kOpen };
constexpr std::size_t kRegistryPathBytes = 4096;
struct RegistrySlot {
  std::atomic<int> state{kFree};
  char path[kRegistryPathBytes] = {};
};
RegistrySlot registry_slots[kMaxOpenTemporaryFiles];
static_assert(std::atomic<int>::is_always_lock_free, "slots are read from a signal handler");

int register_open_temporary(const std::filesystem::path& path) {
  const std::string& text = path.native();
  if (text.size() >= kRegistryPathBytes) return -1;
  for (std::size_t i = 0; i < kMaxOpenTemporaryFiles; ++i) {
    int expected = kFree;
    if (!registry_slots[i].state.compare_exchange_strong(expected, kClaimed)) continue;
    std::memcpy(registry_slots[i].path, text.c_str(), text.size() + 1);
    registry_slots[i].state.store(kOpen);
    return static_cast<int>(i);
  }
  return -1;  // more open partial files than slots: the extra ones are only cleaned up normally
}

void unregister_open_temporary(int slot) {
  if (slot >= 0) registry_slots[slot].state.store(kFree);
}

// The pid in `name` = "<prefix><digits>": -1 when the rest is not a number (no writer names its
// partial so), 0 when `name` does not start with `prefix`.
pid_t partial_owner(const std::string& name, const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0) return 0;
  const std::string pid_text = name.substr(prefix.size());
  if (pid_text.empty() || pid_text.size() > 10 ||
      pid_text.find_first_not_of("0123456789") != std::string::npos)
    return -1;
  const long long pid_value = std::stoll(pid_text);
  if (pid_value <= 0 || pid_value > std::numeric_limits<pid_t>::max()) return -1;
  return static_cast<pid_t>(pid_value);
}

enum class Holding { kYes, kNo, kCannotTell };

// Whether process `pid` has `partial` open: every writer holds its partial file or folder open
// from creating it to committing it (PartialFile, PartialFolder), so a live process that does not
// is not its writer (its pid was reused, or it is another program, as pid 1 is).
Holding process_holds(pid_t pid, const std::filesystem::path& partial) {
  struct stat target {};
  if (stat(partial.c_str(), &target) != 0) return Holding::kCannotTell;
  const std::filesystem::path descriptors = fmt::format("/proc/{}/fd", pid);
  std::error_code error;
  std::filesystem::directory_iterator it(descriptors, error);
  if (error) return Holding::kCannotTell;  // no /proc, or another user's process
  for (; !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    struct stat open_file {};
    if (stat(it->path().c_str(), &open_file) == 0 && open_file.st_dev == target.st_dev &&
        open_file.st_ino == target.st_ino)
      return Holding::kYes;
  }
  return error ? Holding::kCannotTell : Holding::kNo;
}

// A partial no writer can still be writing: its name holds no pid, its process is gone, or its
// process does not have it open.
bool abandoned(pid_t pid, const std::filesystem::path& partial) {
  if (pid < 0) return true;
  if (pid == getpid()) return false;
  // kill(pid, 0) fails with ESRCH only when no such process exists.
  if (kill(pid, 0) != 0 && errno == ESRCH) return true;
  return process_holds(pid, partial) == Holding::kNo;
}

// The descriptor a writer holds its partial by (see process_holds): -1 when it cannot be opened,
// and the writer then fails with its own error when it creates the file.
int hold_open(const std::filesystem::path& partial, int flags) {
  return open(partial.c_str(), flags | O_CLOEXEC, 0666);
}

void release_hold(int& descriptor) {
  if (descriptor >= 0) close(descriptor);
  descriptor = -1;
}

[[noreturn]] void fail_folder_commit(const std::filesystem::path& output, const std::error_code& error) {
  throw DataError(output.string(), "",
                  fmt::format("cannot move the finished folder into place: {}", error.message()));
}

// File systems without RENAME_EXCHANGE: the old folder is moved aside first (and back on failure).
void replace_folder_by_renames(const std::filesystem::path& built, const std::filesystem::path& output) {
  const std::filesystem::path old = output.string() + fmt::format(".old-{}", getpid());
  std::error_code error;
  std::filesystem::rename(output, old, error);
  if (error) fail_folder_commit(output, error);
  std::filesystem::rename(built, output, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::rename(old, output, ignored);
    fail_folder_commit(output, error);
  }
  std::filesystem::remove_all(old, error);
}

// "out/" names the folder "out": its partial is the sibling "out.partial-<pid>", not "out/.partial-<pid>".
std::filesystem::path without_trailing_separator(const std::filesystem::path& output) {
  return output.has_filename() || !output.has_parent_path() ? output : output.parent_path();
}

}  // namespace

std::filesystem::path partial_output_path(const std::filesystem::path& output) {
  std::filesystem::path partial = without_trailing_separator(output);
  partial += fmt::format(".partial-{}", getpid());
  return partial;
}

void remove_abandoned_partial_outputs(const std::filesystem::path& named_output) {
  const std::filesystem::path output = without_trailing_separator(named_output);
  std::error_code error;
  const std::filesystem::path folder = output.has_parent_path() ? output.parent_path() : ".";
  const std::string prefix = output.filename().string() + ".partial-";
  for (auto it = std::filesystem::directory_iterator(folder, error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    const pid_t pid = partial_owner(it->path().filename().string(), prefix);
    if (pid != 0 && abandoned(pid, it->path())) {
      std::error_code ignored;
      std::filesystem::remove_all(it->path(), ignored);
    }
  }
}

void remove_open_temporary_files() noexcept {
  for (RegistrySlot& slot : registry_slots) {
    if (slot.state.load() == kOpen) unlink(slot.path);
  }
}

// ---------------------------------------------------------------------------------------------

PartialFile::PartialFile(std::filesystem::path output)
    : output_(std::move(output)), partial_path_(partial_output_path(output_)) {
  remove_abandoned_partial_outputs(output_);
  // Registered before the writer creates the file: an interrupt between creating and registering it
  // would otherwise leave it behind (unlinking a path not yet created is harmless).
  registry_slot_ = register_open_temporary(partial_path_);
  holder_ = hold_open(partial_path_, O_RDONLY | O_CREAT);
}

PartialFile::~PartialFile() {
  if (!committed_) {
    std::error_code error;
    std::filesystem::remove(partial_path_, error);
  }
  release_hold(holder_);
  unregister_open_temporary(registry_slot_);  // after the removal: an interrupt before it unlinks too
}

void PartialFile::commit() {
  std::error_code error;
  std::filesystem::rename(partial_path_, output_, error);
  if (error) {
    throw DataError(output_.string(), "",
                    fmt::format("cannot rename the finished output into place: {}", error.message()));
  }
  committed_ = true;
  release_hold(holder_);
  unregister_open_temporary(registry_slot_);  // after the rename: an interrupt now keeps the output
  registry_slot_ = -1;
}

// ---------------------------------------------------------------------------------------------

PartialFolder::PartialFolder(std::filesystem::path output)
    : output_(std::move(output)), partial_path_(partial_output_path(output_)) {
  remove_abandoned_partial_outputs(output_);
  std::error_code error;
  std::filesystem::remove_all(partial_path_, error);
  if (!error) std::filesystem::create_directories(partial_path_, error);
  if (error) {
    throw DataError(output_.string(), "",
                    fmt::format("cannot create the folder {}: {}", partial_path_.string(), error.message()));
  }
  holder_ = hold_open(partial_path_, O_RDONLY | O_DIRECTORY);
}

PartialFolder::~PartialFolder() {
  std::error_code error;
  if (!committed_) std::filesystem::remove_all(partial_path_, error);
  release_hold(holder_);
}

void PartialFolder::commit() {
  std::error_code error;
  if (!std::filesystem::exists(output_, error)) {
    std::filesystem::rename(partial_path_, output_, error);
    if (error) fail_folder_commit(output_, error);
  } else if (renameat2(AT_FDCWD, partial_path_.c_str(), AT_FDCWD, output_.c_str(), RENAME_EXCHANGE) != 0) {
    replace_folder_by_renames(partial_path_, output_);
  }
  committed_ = true;
  release_hold(holder_);
  std::filesystem::remove_all(partial_path_, error);  // after a swap, the old folder is here
}

// ---------------------------------------------------------------------------------------------

void write_bytes_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                            std::string_view what) {
  PartialFile partial(path);
  {
    std::ofstream out(partial.path(), std::ios::binary | std::ios::trunc);
    if (!out)
      throw DataError(path.string(), "",
                      fmt::format("cannot write {}: cannot create {}", what, partial.path().string()));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    // Checked after close(): a full disk may only show when the buffer is flushed, and renaming the
    // cut-off file into place would make it look like a whole one.
    out.close();
    if (!out)
      throw DataError(path.string(), "",
                      fmt::format("cannot write {}: writing {} failed", what, partial.path().string()));
  }
  try {
    partial.commit();
  } catch (const DataError& error) {
    throw DataError(path.string(), "", fmt::format("cannot write {}: {}", what, error.reason()));
  }
}

void write_text_file_atomically(const std::filesystem::path& path, std::string_view text,
                                std::string_view what) {
  std::error_code error;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), error);
  write_bytes_atomically(path, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, what);
}

}  // namespace gnssguard
