// Exit codes of every gnssguard executable, and of `gnssguard run`, which passes a stage's on.
#pragma once

namespace gnssguard {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      ///< unexpected failure (a bug, out of memory)
  kExitConfigError = 2,  ///< bad manifest or command line
  kExitDataError = 3,    ///< bad input file or dataset
  kExitNumericError = 4,
  kExitInterrupted = 130,  ///< SIGINT/SIGTERM; a stage killed by another signal exits 128 + signal
};

}  // namespace gnssguard
