// A scratch folder for a fuzz target's per-execution files: one per fuzzing process (libFuzzer's
// -jobs/-workers run several), removed at exit, and in memory when the system has /dev/shm, since
// every execution writes and reads files there.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace gnssguard::fuzz {

class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& target)
      : path_((std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm")
                                                         : std::filesystem::temp_directory_path()) /
              ("gnssguard-fuzz-" + target + "-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace gnssguard::fuzz
