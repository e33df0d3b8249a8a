// The lock a local run holds on its experiment folder, so two runs into one --out cannot both write
// the same outputs (the later files winning, the earlier run reporting results that are gone).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace gnssguard {

/// An exclusive flock(2) on <run_dir>/.gnssguard-run.lock, held while the object lives (and dropped by
/// the kernel if the driver dies, so a killed run leaves no stale lock). The file holds one line
/// naming the holder (pid, seed, manifest, start time) for the message a second run prints. The
/// file itself stays: removing it would let a third run lock a new file while the second waits on
/// the old one.
class RunLock {
 public:
  /// Takes the lock for a `gnssguard run` of `manifest` with `seed` (both written into the holder's
  /// line with the pid and the time). When another run holds it: with `wait`, blocks until it is
  /// released; without, a ConfigError (exit 2) naming the folder and the holder's line.
  RunLock(const std::filesystem::path& run_dir, const std::string& manifest, std::uint64_t seed, bool wait);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  static std::filesystem::path lock_file(const std::filesystem::path& run_dir);

 private:
  int fd_ = -1;
};

}  // namespace gnssguard
