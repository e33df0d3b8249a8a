// The messages of the run's own errors.
#include "experiment/run_failed.hpp"

#include <fmt/format.h>
#include <string.h>

#include <utility>

namespace gnssguard {

RunFailed::RunFailed(std::string manifest, std::string what_failed, std::string reason, int exit_code)
    : Error(std::move(manifest), std::move(what_failed), std::move(reason)), exit_code_(exit_code) {}

StageFailed::StageFailed(const std::string& manifest, const std::string& stage, int exit_code, double seconds)
    : RunFailed(manifest, stage,
                fmt::format("stage failed (exit {}) after {:.1f} s; its error is above", exit_code, seconds),
                exit_code) {}

RunInterrupted::RunInterrupted(const std::string& manifest, const std::string& running, int signal_number,
                               int stage_exit_code)
    : RunFailed(manifest, running,
                stage_exit_code == 0
                    ? fmt::format("interrupted by SIG{} as this stage finished (its output is complete); "
                                  "no further stage was started",
                                  sigabbrev_np(signal_number))
                    : fmt::format("interrupted by SIG{} while this stage ran; passed on to it, it stopped "
                                  "(exit {}) and committed nothing",
                                  sigabbrev_np(signal_number), stage_exit_code),
                128 + signal_number) {}

JobsFailed::JobsFailed(const std::string& manifest, std::size_t failed, std::size_t total, int exit_code)
    : RunFailed(manifest, "--wait",
                fmt::format("{} of {} jobs failed; each is listed above with its log", failed, total),
                exit_code) {}

}  // namespace gnssguard
