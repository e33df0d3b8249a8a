// The errors of `gnssguard run` itself, beside core/error.hpp's: what it started failed. Each names
// the manifest and carries the exit code of what failed, so `gnssguard run` exits as it did.
#pragma once

#include <cstddef>
#include <string>

#include "core/error.hpp"

namespace gnssguard {

/// A stage or job that `gnssguard run` started failed (it printed why). exit_code() is its own:
/// 2 configuration, 3 data, 4 numerics, 130 interrupted, 128 + signal when killed.
class RunFailed : public Error {
 public:
  RunFailed(std::string manifest, std::string what_failed, std::string reason, int exit_code);
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// A stage that exited non-zero.
class StageFailed : public RunFailed {
 public:
  StageFailed(const std::string& manifest, const std::string& stage, int exit_code, double seconds);
};

/// SIGINT or SIGTERM reached the driver while a stage ran: it was passed on to the stage, which
/// stopped without committing, and the run ends with 128 + the signal (130, 143). Not a StageFailed,
/// so a sweep stops here instead of going on with its next run.
class RunInterrupted : public RunFailed {
 public:
  /// `running` says which stage of which run ("[6/9] evaluate of experiment paper (seed 2)").
  RunInterrupted(const std::string& manifest, const std::string& running, int signal_number,
                 int stage_exit_code);
};

/// Jobs that failed under --wait; the exit code is the first failed stage's.
class JobsFailed : public RunFailed {
 public:
  JobsFailed(const std::string& manifest, std::size_t failed, std::size_t total, int exit_code);
};

}  // namespace gnssguard
