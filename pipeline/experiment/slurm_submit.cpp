// Planning the jobs of an experiment or a sweep and submitting them.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <iostream>

#include "experiment/batch_script.hpp"
#include "experiment/slurm_executor.hpp"
#include "experiment/stage_settings_check.hpp"
#include "experiment/sweep_driver.hpp"
#include "io/atomic_output.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

/// A job to submit, its dependencies as positions of earlier jobs in the list.
struct PlannedJob {
  BatchJob job;
  std::vector<std::size_t> after_ok, after_any;
};

bool reads_output_of(const StagePlan& reader, const StagePlan& writer) {
  const std::string output = writer.output.string();
  for (const PlannedInput& input : reader.inputs) {
    const std::string path = input.path.string();
    if (path == output || path.starts_with(output + "/")) return true;
  }
  return false;
}

JobStep stage_step(const StagePlan& plan, const fs::path& manifest_path, std::uint64_t seed,
                   const DriverOptions& options) {
  return {plan.stage, options.bin_dir / ("gnssguard-" + plan.stage),
          stage_command_line(plan, manifest_path, seed, options.threads)};
}

/// Chooses which of `steps` (positions in `plans`) run, exactly as the local driver decides: not
/// up to date, forced, or reading the output of a stage that runs. Appends one job per chosen stage;
/// returns, per position, the job that runs it (or npos).
std::vector<std::size_t> plan_stage_jobs(const std::vector<StagePlan>& plans,
                                         const std::vector<std::size_t>& steps, const Manifest& manifest,
                                         const fs::path& manifest_path, std::uint64_t seed,
                                         const DriverOptions& options, const std::string& prefix,
                                         std::vector<PlannedJob>& jobs) {
  std::vector<std::size_t> job_of(plans.size(), std::string::npos);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const std::size_t i = steps[k];
    std::vector<std::size_t> after;
    for (std::size_t j = 0; j < i; ++j) {
      if (job_of[j] != std::string::npos && reads_output_of(plans[i], plans[j])) after.push_back(job_of[j]);
    }
    const std::string tag = fmt::format("{}[{}/{}] {}", prefix, k + 1, steps.size(), plans[i].stage);
    if (!options.force && after.empty() && stage_up_to_date(plans[i], manifest, seed)) {
      std::cout << fmt::format("{}: up to date ({})\n", tag, plans[i].output.string());
      continue;
    }
    std::cout << fmt::format("{}: to submit\n", tag);
    job_of[i] = jobs.size();
    BatchJob job{plans[i].stage,
                 fmt::format("stage {} of {}", plans[i].stage, manifest_path.string()),
                 {JobTask{"", {stage_step(plans[i], manifest_path, seed, options)}}},
                 false,
                 {},
                 {}};
    jobs.push_back({std::move(job), after, {}});
  }
  return job_of;
}

/// A run's task of the sweep's array: its per-run stages that must run (none: the run is done).
JobTask plan_run_task(const SweepPlan& sweep, const PreparedRun& run,
                      const std::vector<std::size_t>& shared_job_of, const DriverOptions& options,
                      std::set<std::size_t>& after) {
  JobTask task{run.run.id, {}};
  std::vector<bool> runs(run.plans.size(), false);
  for (std::size_t i : sweep.run_steps) {
    bool reads_running = false;
    for (std::size_t j = 0; j < i; ++j) {
      if (!reads_output_of(run.plans[i], run.plans[j])) continue;
      if (shared_job_of[j] != std::string::npos) after.insert(shared_job_of[j]);
      reads_running = reads_running || runs[j] || shared_job_of[j] != std::string::npos;
    }
    runs[i] =
        options.force || reads_running || !stage_up_to_date(run.plans[i], run.manifest, run.settings.seed);
    if (runs[i])
      task.steps.push_back(stage_step(run.plans[i], run.manifest_path, run.settings.seed, options));
  }
  return task;
}

/// `gnssguard run MANIFEST --table-only` with the same folders and seed as this submission.
JobStep table_step(const DriverOptions& options) {
  std::vector<std::string> arguments = {"run", options.manifest.string(), "--table-only"};
  if (!options.overrides.runs_dir.empty())
    arguments.insert(arguments.end(), {"--out", options.overrides.runs_dir.string()});
  if (!options.overrides.reports_dir.empty())
    arguments.insert(arguments.end(), {"--reports", options.overrides.reports_dir.string()});
  if (!options.overrides.data_root.empty())
    arguments.insert(arguments.end(), {"--data-root", options.overrides.data_root.string()});
  if (options.overrides.seed)
    arguments.insert(arguments.end(), {"--seed", std::to_string(*options.overrides.seed)});
  return {"sweep-table", options.bin_dir / "gnssguard", arguments};
}

std::vector<PlannedJob> plan_sweep_jobs(const SweepPlan& sweep, const DriverOptions& options) {
  std::vector<PlannedJob> jobs;
  const PreparedRun& reference = sweep.runs.front();
  const std::vector<std::size_t> shared_job_of =
      plan_stage_jobs(reference.plans, sweep.shared_steps, reference.manifest, sweep.shared_manifest(),
                      reference.settings.seed, options, "shared ", jobs);
  const std::size_t shared_jobs = jobs.size();
  BatchJob array{
      "runs",
      fmt::format("the per-run stages of sweep {}, one run per array task", options.manifest.string()),
      {},
      true,
      {},
      {}};
  std::set<std::size_t> after;
  for (const PreparedRun& run : sweep.runs) {
    JobTask task = plan_run_task(sweep, run, shared_job_of, options, after);
    if (task.steps.empty()) continue;
    std::vector<std::string> stages;
    for (const JobStep& step : task.steps) stages.push_back(step.stage);
    std::cout << fmt::format("run {}/{} {}: array task {}: {}\n", run.run.index + 1, sweep.runs.size(),
                             run.run.id, array.tasks.size(), fmt::join(stages, " "));
    array.tasks.push_back(std::move(task));
  }
  if (!array.tasks.empty()) jobs.push_back({std::move(array), {after.begin(), after.end()}, {}});
  if (jobs.empty()) return jobs;
  std::vector<std::size_t> before_table;
  for (std::size_t j = jobs.size() > shared_jobs ? shared_jobs : 0; j < jobs.size(); ++j)
    before_table.push_back(j);
  BatchJob table{"sweep-table",
                 fmt::format("the table of sweep {} (sweep.csv, sweep.h5)", options.manifest.string()),
                 {JobTask{"", {table_step(options)}}},
                 false,
                 {},
                 {}};
  jobs.push_back({std::move(table), {}, before_table});
  return jobs;
}

/// Refuses to submit while jobs of the last submission are queued or running: they would race the new ones.
void require_no_active_jobs(const fs::path& folder) {
  const std::vector<JobEntry> entries = current_jobs(read_job_table(folder));
  if (entries.empty()) return;
  const std::map<std::string, std::string> queue = queued_job_states();
  std::vector<std::string> active;
  for (const JobEntry& entry : entries) {
    if (queue.contains(entry.job_id)) active.push_back(entry.job_id);
  }
  if (!active.empty()) {
    throw ConfigError((folder / "jobs.tsv").string(), "--executor slurm",
                      fmt::format("{} jobs of this experiment are still queued or running ({}); wait for "
                                  "them, or gnssguard cancel MANIFEST",
                                  active.size(), fmt::join(active, " ")));
  }
}

/// The jobs.tsv lines of one submitted job: one per task.
std::vector<JobEntry> job_entries(const BatchJob& job, const std::string& id, const fs::path& folder,
                                  const fs::path& script) {
  const long long now =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  std::vector<JobEntry> entries;
  for (std::size_t k = 0; k < job.tasks.size(); ++k) {
    const std::string job_id = job.array ? fmt::format("{}_{}", id, k) : id;
    std::vector<std::string> stages;
    for (const JobStep& step : job.tasks[k].steps) stages.push_back(step.stage);
    entries.push_back({job_id, job.name, job.tasks[k].run_id, stages, now, script,
                       job_log_path(folder, job.name, job_id), job_outcome_path(folder, job.name, job_id)});
  }
  return entries;
}

std::vector<JobEntry> submit_jobs(std::vector<PlannedJob>& jobs, const SlurmSettings& slurm,
                                  const std::string& experiment, const fs::path& folder) {
  fs::create_directories(folder);
  std::vector<std::string> ids;
  std::vector<JobEntry> submitted;
  for (PlannedJob& planned : jobs) {
    for (std::size_t j : planned.after_ok) planned.job.after_ok.push_back(ids[j]);
    for (std::size_t j : planned.after_any) planned.job.after_any.push_back(ids[j]);
    const fs::path script = folder / (planned.job.name + ".sbatch");
    write_text_file_atomically(script,
                               batch_script_text(planned.job, slurm, experiment, folder, fs::current_path()),
                               "the batch script");
    ids.push_back(submit_batch_script(script.string()));
    std::vector<JobEntry> entries = job_entries(planned.job, ids.back(), folder, script);
    append_job_table(folder,
                     entries);  // at once, so that a later refusal leaves what was submitted on record
    std::vector<std::string> after = planned.job.after_ok;
    after.insert(after.end(), planned.job.after_any.begin(), planned.job.after_any.end());
    std::cout << fmt::format(
                     "submitted {}: job {}{}{}\n", planned.job.name, ids.back(),
                     planned.job.array ? fmt::format(" (array of {} tasks)", planned.job.tasks.size()) : "",
                     after.empty() ? "" : fmt::format(" after {}", fmt::join(after, " ")))
              << std::flush;
    submitted.insert(submitted.end(), entries.begin(), entries.end());
  }
  return submitted;
}

void print_dry_run(const std::vector<PlannedJob>& jobs) {
  for (const PlannedJob& planned : jobs) {
    std::cout << fmt::format(
        "would submit {}{}\n", planned.job.name,
        planned.job.array ? fmt::format(" (array of {} tasks)", planned.job.tasks.size()) : "");
  }
}

void write_sweep_manifests(const SweepPlan& sweep) {
  if (!sweep.shared_steps.empty())
    write_text_file_atomically(sweep.shared_manifest(), sweep.runs.front().run.manifest_text,
                               "the run manifest");
  for (const PreparedRun& run : sweep.runs)
    write_text_file_atomically(run.manifest_path, run.run.manifest_text, "the run manifest");
}

}  // namespace

void submit_to_slurm(const DriverOptions& options, const Manifest& manifest) {
  const std::optional<SweepSpec> spec = read_sweep(manifest);
  const ExperimentSettings settings = read_experiment(manifest, options.overrides);
  const SlurmSettings slurm = apply_overrides(settings.slurm, options.slurm);
  const fs::path folder = fs::absolute(slurm_folder(settings.run_dir()));
  if (!options.dry_run) require_no_active_jobs(folder);
  std::vector<PlannedJob> jobs;
  std::optional<SweepPlan> sweep;
  if (spec) {
    sweep = plan_sweep(options, manifest, *spec);
    std::cout << fmt::format("sweep {}: {} runs -> {} (executor slurm)\n", settings.name, sweep->runs.size(),
                             settings.run_dir().string());
    jobs = plan_sweep_jobs(*sweep, options);
  } else {
    check_experiment_settings(manifest, settings);  // as plan_sweep checks every run: before any job exists
    std::cout << fmt::format("experiment {} (seed {}): {} -> {} (executor slurm)\n", settings.name,
                             settings.seed, options.manifest.string(), settings.run_dir().string());
    const std::vector<StagePlan> plans = plan_experiment(settings);
    const auto [first, last] = stage_window(settings.stages, options);
    std::vector<std::size_t> steps;
    for (std::size_t i = first; i <= last; ++i) steps.push_back(i);
    plan_stage_jobs(plans, steps, manifest, options.manifest, settings.seed, options, "", jobs);
  }
  if (options.dry_run) return print_dry_run(jobs);
  if (jobs.empty()) {
    std::cout << "slurm: nothing to submit, every stage is up to date\n";
    if (spec) write_sweep_table_from_records(options, manifest, *spec);
    return;
  }
  if (sweep) write_sweep_manifests(*sweep);
  const std::vector<JobEntry> submitted = submit_jobs(jobs, slurm, settings.name, folder);
  std::cout << fmt::format(
                   "slurm: {} jobs submitted ({} counting each array task); {}; gnssguard status {}\n",
                   jobs.size(), submitted.size(), (folder / "jobs.tsv").string(), options.manifest.string())
            << std::flush;
  if (!options.wait) return;
  const JobsEnded ended = wait_for_jobs(submitted);
  if (ended.failed > 0)
    throw JobsFailed(options.manifest.string(), ended.failed, submitted.size(), ended.exit_code);
}

}  // namespace gnssguard
