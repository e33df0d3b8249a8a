// --wait: following submitted jobs to their end, and what each ended as.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

#include "experiment/slurm_executor.hpp"

namespace gnssguard {

JobOutcome job_outcome(const JobEntry& entry, const std::map<std::string, std::string>& accounted) {
  if (const std::optional<OutcomeRecord> record = read_outcome(entry)) {
    if (record->exit_code == 0) return {"ok", false, 0};
    return {fmt::format("failed at {} (exit {})", record->stage, record->exit_code), true, record->exit_code};
  }
  if (const auto state = accounted.find(entry.job_id); state != accounted.end()) {
    const bool failed = state->second != "COMPLETED";
    return {fmt::format("{} (sacct; no outcome record)", state->second), failed, failed ? 1 : 0};
  }
  return {"ended without an outcome record (cancelled, killed, or a job it depends on failed)", true, 1};
}

JobsEnded wait_for_jobs(const std::vector<JobEntry>& entries) {
  std::string last_progress;
  auto poll = std::chrono::milliseconds(1000);
  while (true) {
    const std::map<std::string, std::string> queue = queued_job_states();
    std::size_t queued = 0, running = 0;
    for (const JobEntry& entry : entries) {
      const auto state = queue.find(entry.job_id);
      if (state == queue.end()) continue;
      (state->second == "PENDING" ? queued : running) += 1;
    }
    const std::size_t done = entries.size() - queued - running;
    const std::string progress =
        fmt::format("slurm: {}/{} jobs done, {} running, {} queued", done, entries.size(), running, queued);
    if (progress != last_progress) {
      std::cout << progress << "\n" << std::flush;
      last_progress = progress;
      poll = std::chrono::milliseconds(1000);
    }
    if (queued + running == 0) break;
    std::this_thread::sleep_for(poll);
    poll = std::min(poll * 2,
                    std::chrono::milliseconds(10000));  // quick on a test cluster, polite on a real one
  }
  std::vector<std::string> without_record;
  for (const JobEntry& entry : entries) {
    if (!read_outcome(entry)) without_record.push_back(entry.job_id);
  }
  const std::map<std::string, std::string> accounted = accounted_job_states(without_record);
  JobsEnded ended;
  for (const JobEntry& entry : entries) {
    const JobOutcome outcome = job_outcome(entry, accounted);
    if (!outcome.failed) continue;
    if (ended.failed++ == 0) ended.exit_code = outcome.exit_code;
    std::cerr << fmt::format("failed: job {} ({}{}): {}; log {}\n", entry.job_id, entry.name,
                             entry.run_id.empty() ? "" : ", run " + entry.run_id, outcome.text,
                             entry.log.string());
  }
  return ended;
}

}  // namespace gnssguard
