// `gnssguard status` and `gnssguard cancel`.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>

#include "experiment/slurm_executor.hpp"
#include "experiment/sweep_plan.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

/// What status knows about the experiment's jobs: jobs.tsv, the queue, and sacct where it answers.
struct JobKnowledge {
  std::vector<JobEntry> entries;
  std::map<std::string, std::string> queue;
  std::map<std::string, std::string> accounted;
};

JobKnowledge know_jobs(const fs::path& folder) {
  JobKnowledge knowledge{read_job_table(folder), {}, {}};
  if (knowledge.entries.empty()) return knowledge;
  if (on_path("squeue")) knowledge.queue = queued_job_states();
  std::vector<std::string> unknown;
  for (const JobEntry& entry : current_jobs(knowledge.entries)) {
    if (!knowledge.queue.contains(entry.job_id) && !read_outcome(entry)) unknown.push_back(entry.job_id);
  }
  knowledge.accounted = accounted_job_states(unknown);
  return knowledge;
}

/// A queued array task or job runs its stages in order: the first not done is the one running.
bool first_pending_stage(const JobEntry& entry, const std::string& stage, const std::vector<StagePlan>& plans,
                         const Manifest& manifest, std::uint64_t seed) {
  for (const std::string& own : entry.stages) {
    if (own == stage) return true;
    for (const StagePlan& plan : plans) {
      if (plan.stage == own && !stage_up_to_date(plan, manifest, seed)) return false;
    }
  }
  return true;
}

std::string stage_state(const StagePlan& plan, const std::vector<StagePlan>& plans, const Manifest& manifest,
                        std::uint64_t seed, const std::string& run_id, const JobKnowledge& jobs) {
  if (stage_up_to_date(plan, manifest, seed)) return "done";
  const JobEntry* entry = current_job(jobs.entries, run_id, plan.stage);
  if (!entry) return "not submitted";
  if (const auto state = jobs.queue.find(entry->job_id); state != jobs.queue.end()) {
    if (state->second == "PENDING") return fmt::format("queued (job {})", entry->job_id);
    const bool running = first_pending_stage(*entry, plan.stage, plans, manifest, seed);
    return fmt::format("{} (job {})", running ? "running" : "queued", entry->job_id);
  }
  if (const std::optional<OutcomeRecord> record = read_outcome(*entry)) {
    if (record->exit_code == 0)
      return fmt::format("not done: job {} ended well but the output no longer matches the manifest",
                         entry->job_id);
    if (record->stage == plan.stage) {
      return fmt::format("failed (job {}, exit {}, {} - {}); log {}", entry->job_id, record->exit_code,
                         record->start, record->end, entry->log.string());
    }
    return fmt::format("not run ({} failed first in job {}; log {})", record->stage, entry->job_id,
                       entry->log.string());
  }
  if (const auto state = jobs.accounted.find(entry->job_id); state != jobs.accounted.end()) {
    return fmt::format("{} (job {}, sacct); log {}", state->second == "COMPLETED" ? "not done" : "failed",
                       entry->job_id, entry->log.string());
  }
  return fmt::format(
      "cancelled (job {} ended without an outcome record: cancelled, killed, or a job it depends on failed)",
      entry->job_id);
}

void print_stage_lines(const std::vector<StagePlan>& plans, const std::vector<std::size_t>& steps,
                       const Manifest& manifest, std::uint64_t seed, const std::string& run_id,
                       const JobKnowledge& jobs, const std::string& indent) {
  for (std::size_t i : steps) {
    std::cout << fmt::format("{}{:<14} {}\n", indent, plans[i].stage,
                             stage_state(plans[i], plans, manifest, seed, run_id, jobs));
  }
}

std::string table_state(const SweepPlan& sweep, const JobKnowledge& jobs) {
  const JobEntry* entry = current_job(jobs.entries, "", "sweep-table");
  if (entry && jobs.queue.contains(entry->job_id)) {
    return fmt::format("{} (job {})", jobs.queue.at(entry->job_id) == "PENDING" ? "queued" : "running",
                       entry->job_id);
  }
  const fs::path csv = sweep.settings.run_dir() / "sweep.csv";
  return fs::exists(csv) ? fmt::format("written: {}", csv.string()) : "not written";
}

void print_sweep_status(const SweepPlan& sweep, const JobKnowledge& jobs) {
  std::cout << fmt::format("sweep {}: {} runs in {}\n", sweep.settings.name, sweep.runs.size(),
                           sweep.settings.run_dir().string());
  const PreparedRun& reference = sweep.runs.front();
  if (!sweep.shared_steps.empty()) std::cout << "shared stages:\n";
  print_stage_lines(reference.plans, sweep.shared_steps, reference.manifest, reference.settings.seed, "",
                    jobs, "  ");
  for (const PreparedRun& run : sweep.runs) {
    std::cout << fmt::format("run {}/{} {}:\n", run.run.index + 1, sweep.runs.size(), run.run.id);
    print_stage_lines(run.plans, sweep.run_steps, run.manifest, run.settings.seed, run.run.id, jobs, "  ");
  }
  std::cout << fmt::format("table: {}\n", table_state(sweep, jobs));
}

}  // namespace

int print_experiment_status(const DriverOptions& options) {
  const Manifest manifest = Manifest::load(options.manifest);
  const ExperimentSettings settings = read_experiment(manifest, options.overrides);
  const fs::path folder = slurm_folder(settings.run_dir());
  const JobKnowledge jobs = know_jobs(folder);
  if (jobs.entries.empty())
    std::cout << fmt::format("(no Slurm jobs recorded in {})\n", (folder / "jobs.tsv").string());
  if (const std::optional<SweepSpec> spec = read_sweep(manifest)) {
    print_sweep_status(plan_sweep(options, manifest, *spec), jobs);
    return 0;
  }
  std::cout << fmt::format("experiment {}: {}\n", settings.name, settings.run_dir().string());
  const std::vector<StagePlan> plans = plan_experiment(settings);
  const auto [first, last] = stage_window(settings.stages, options);
  std::vector<std::size_t> steps;
  for (std::size_t i = first; i <= last; ++i) steps.push_back(i);
  print_stage_lines(plans, steps, manifest, settings.seed, "", jobs, "  ");
  return 0;
}

int cancel_experiment(const DriverOptions& options) {
  const Manifest manifest = Manifest::load(options.manifest);
  const ExperimentSettings settings = read_experiment(manifest, options.overrides);
  const std::vector<JobEntry> entries = read_job_table(slurm_folder(settings.run_dir()));
  const std::map<std::string, std::string> queue =
      entries.empty() ? std::map<std::string, std::string>{} : queued_job_states();
  std::vector<std::string> active;
  for (const JobEntry& entry : entries) {
    // A job already ending (COMPLETING, e.g. just cancelled) needs no second scancel.
    if (const auto state = queue.find(entry.job_id); state != queue.end() && state->second != "COMPLETING")
      active.push_back(entry.job_id);
  }
  if (active.empty()) {
    std::cout << fmt::format("gnssguard cancel: no job of {} is queued or running\n", settings.name);
    return 0;
  }
  cancel_jobs(active);
  std::cout << fmt::format("gnssguard cancel: cancelled {} jobs of {}: {}\n", active.size(), settings.name,
                           fmt::join(active, " "));
  return 0;
}

}  // namespace gnssguard
