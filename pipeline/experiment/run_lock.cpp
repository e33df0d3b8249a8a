// flock on the experiment folder's lock file.
#include "experiment/run_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <iostream>

#include "core/error.hpp"

namespace gnssguard {
namespace {

std::string holder_line(int fd) {
  char buffer[512] = {};
  const ssize_t got = pread(fd, buffer, sizeof(buffer) - 1, 0);
  std::string line = got > 0 ? std::string(buffer, static_cast<std::size_t>(got)) : std::string();
  if (const auto end = line.find('\n'); end != std::string::npos) line.resize(end);
  return line.empty() ? "a run that has not yet written its pid" : line;
}

}  // namespace

std::filesystem::path RunLock::lock_file(const std::filesystem::path& run_dir) {
  return run_dir / ".gnssguard-run.lock";
}

RunLock::RunLock(const std::filesystem::path& run_dir, const std::string& manifest, std::uint64_t seed,
                 bool wait) {
  const std::filesystem::path file = lock_file(run_dir);
  std::error_code error;
  std::filesystem::create_directories(run_dir, error);
  // O_CLOEXEC: a stage must not inherit the lock and keep it after the driver is gone.
  fd_ = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw DataError(file.string(), "",
                    fmt::format("cannot open the run's lock file: {}", std::strerror(errno)));
  }
  int locked = 0;
  while ((locked = flock(fd_, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
  }
  if (locked != 0 && errno == EWOULDBLOCK) {
    const std::string other = holder_line(fd_);
    if (!wait) {
      close(fd_);
      fd_ = -1;
      throw ConfigError(manifest, "--out",
                        fmt::format("{} is in use by another run ({}); wait for it, give another --out, or "
                                    "pass --wait-lock to queue behind it",
                                    run_dir.string(), other));
    }
    std::cout << fmt::format("waiting for {} (held by {})\n", file.string(), other) << std::flush;
    while ((locked = flock(fd_, LOCK_EX)) != 0 && errno == EINTR) {
    }
  }
  if (locked != 0) {
    const int reason = errno;
    close(fd_);
    fd_ = -1;
    throw DataError(file.string(), "", fmt::format("cannot lock the run folder: {}", std::strerror(reason)));
  }
  const std::time_t now = std::time(nullptr);
  char started[32] = {};
  std::strftime(started, sizeof(started), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string line =
      fmt::format("pid {}, seed {}, gnssguard run {}, started {}\n", getpid(), seed, manifest, started);
  // Best effort: without the line the lock still holds; a second run's message cannot name this one.
  if (ftruncate(fd_, 0) == 0) (void)!pwrite(fd_, line.data(), line.size(), 0);
}

RunLock::~RunLock() {
  if (fd_ >= 0) close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace gnssguard
