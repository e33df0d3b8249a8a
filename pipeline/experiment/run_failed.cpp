// The messages of the run's own errors.
#include "experiment/run_failed.hpp"

#include <fmt/format.h>

#include <utility>

namespace gnssguard {

RunFailed::RunFailed(std::string manifest, std::string what_failed, std::string reason, int exit_code)
    : Error(std::move(manifest), std::move(what_failed), std::move(reason)), exit_code_(exit_code) {}

StageFailed::StageFailed(const std::string& manifest, const std::string& stage, int exit_code, double seconds)
    : RunFailed(manifest, stage,
                fmt::format("stage failed (exit {}) after {:.1f} s; its error is above", exit_code, seconds),
                exit_code) {}

JobsFailed::JobsFailed(const std::string& manifest, std::size_t failed, std::size_t total, int exit_code)
    : RunFailed(manifest, "--wait",
                fmt::format("{} of {} jobs failed; each is listed above with its log", failed, total),
                exit_code) {}

}  // namespace gnssguard
