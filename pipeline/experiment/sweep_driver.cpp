// The sweep driver: shared stages once, then every run, then the summary table.
#include "experiment/sweep_driver.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <optional>

#include "core/error.hpp"
#include "experiment/run_lock.hpp"
#include "experiment/sweep_plan.hpp"
#include "experiment/sweep_summary.hpp"
#include "io/atomic_output.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

void print_sweep_header(const SweepPlan& sweep, const SweepSpec& spec, const DriverOptions& options) {
  std::vector<std::string> axis_keys, shared_names, run_names;
  for (const SweepAxis& axis : spec.axes) axis_keys.push_back(axis.key);
  for (const std::string& stage : sweep.settings.stages)
    (sweep.per_run.contains(stage) ? run_names : shared_names).push_back(stage);
  std::cout << fmt::format("sweep {}: {} runs ({} over {}): {} -> {}\n", sweep.settings.name,
                           sweep.runs.size(), spec.mode == SweepMode::grid ? "grid" : "zip",
                           fmt::join(axis_keys, " x "), options.manifest.string(),
                           sweep.settings.run_dir().string());
  std::cout << fmt::format("shared, run once: {}; per run: {}\n",
                           shared_names.empty() ? "none" : fmt::format("{}", fmt::join(shared_names, " ")),
                           run_names.empty() ? "none" : fmt::format("{}", fmt::join(run_names, " ")))
            << std::flush;
}

/// Shared stages read only their own tables, equal in every run, so run 1's manifest serves them.
/// A failing shared stage stops the sweep (StageFailed): no run could use its output.
void run_shared_stages(const SweepPlan& sweep, const DriverOptions& options,
                       std::vector<StageOutcome>& outcomes) {
  const PreparedRun& reference = sweep.runs.front();
  const fs::path shared_manifest = sweep.shared_manifest();
  if (!options.dry_run && !sweep.shared_steps.empty())
    write_text_file_atomically(shared_manifest, reference.run.manifest_text, "the run manifest");
  for (std::size_t k = 0; k < sweep.shared_steps.size(); ++k) {
    const StagePlan& plan = reference.plans[sweep.shared_steps[k]];
    const std::string tag = fmt::format("shared [{}/{}] {}", k + 1, sweep.shared_steps.size(), plan.stage);
    StageOutcome outcome =
        run_stage(plan, reference.manifest, shared_manifest, reference.settings.seed, options, tag);
    if (!options.dry_run || outcome.skipped) outcomes.push_back(std::move(outcome));
  }
}

/// Runs one run's own stages; a failing stage ends the run and is recorded in its row with the
/// stage's exit code.
SweepRow run_one(const SweepPlan& sweep, const PreparedRun& run, const DriverOptions& options,
                 std::vector<StageOutcome>& outcomes) {
  SweepRow row{run.run.id, RunStatus::ok, "", 0, run.run.value_texts, run.run.value_numbers, {}};
  const std::string progress = fmt::format("run {}/{}", run.run.index + 1, sweep.runs.size());
  std::cout << fmt::format("{} {} -> {}\n", progress, run.run.id, run.manifest_path.parent_path().string())
            << std::flush;
  if (!options.dry_run)
    write_text_file_atomically(run.manifest_path, run.run.manifest_text, "the run manifest");
  for (std::size_t k = 0; k < sweep.run_steps.size(); ++k) {
    const StagePlan& plan = run.plans[sweep.run_steps[k]];
    const std::string tag = fmt::format("{} [{}/{}] {}", progress, k + 1, sweep.run_steps.size(), plan.stage);
    try {
      StageOutcome outcome =
          run_stage(plan, run.manifest, run.manifest_path, run.settings.seed, options, tag);
      outcome.run_id = run.run.id;
      if (!options.dry_run || outcome.skipped) outcomes.push_back(std::move(outcome));
    } catch (const StageFailed& failure) {
      std::cout << fmt::format("{} {}: failed at {} (exit {}): {}\n", progress, run.run.id, plan.stage,
                               failure.exit_code(), failure.what())
                << std::flush;
      row.status = RunStatus::failed;
      row.failed_stage = plan.stage;
      row.exit_code = failure.exit_code();
      break;
    }
  }
  return row;
}

/// Writes sweep.csv and sweep.h5; when runs failed, then throws StageFailed with the first failed
/// run's exit code, so `gnssguard run` exits as that stage did.
void finish_sweep(const SweepPlan& sweep, const SweepSpec& spec, const Manifest& manifest,
                  SweepTable& table) {
  const std::vector<std::string> failed_ids = write_sweep_table(sweep, spec, manifest, table);
  if (failed_ids.empty()) return;
  const auto first_failure = std::find_if(table.rows.begin(), table.rows.end(), [](const SweepRow& row) {
    return row.status == RunStatus::failed;
  });
  std::cerr << fmt::format("gnssguard run: {} of {} runs failed ({}); sweep.csv marks them\n",
                           failed_ids.size(), sweep.runs.size(), fmt::join(failed_ids, " "));
  throw StageFailed(manifest.source(), first_failure->failed_stage, first_failure->exit_code, 0.0);
}

}  // namespace

std::vector<std::string> write_sweep_table(const SweepPlan& sweep, const SweepSpec& spec,
                                           const Manifest& manifest, SweepTable& table) {
  for (std::size_t r = 0; r < sweep.runs.size(); ++r) {
    if (table.rows[r].status == RunStatus::ok) {
      table.rows[r].results = read_run_results(sweep.runs[r].plans, current_result_outputs(sweep.runs[r]));
    }
  }
  const fs::path csv = sweep.settings.run_dir() / "sweep.csv";
  const fs::path h5 = sweep.settings.run_dir() / "sweep.h5";
  write_sweep_summary(table, spec, manifest.source(), csv, h5);
  std::vector<std::string> failed_ids;
  for (const SweepRow& row : table.rows) {
    if (row.status == RunStatus::failed) failed_ids.push_back(row.run_id);
  }
  std::cout << fmt::format("summary: {} runs, {} failed -> {}, {}\n", sweep.runs.size(), failed_ids.size(),
                           csv.string(), h5.string());
  return failed_ids;
}

std::vector<StageOutcome> run_sweep(const DriverOptions& options, const Manifest& manifest,
                                    const SweepSpec& spec) {
  const SweepPlan sweep = plan_sweep(options, manifest, spec);
  // Once the plan (every run's settings) is checked, so a refused sweep leaves no folder behind. Each
  // stage is checked for being up to date again when its turn comes, so a plan made before waiting
  // for the lock is not trusted.
  std::optional<RunLock> lock;
  if (!options.dry_run)
    lock.emplace(sweep.settings.run_dir(), options.manifest.string(), sweep.settings.seed, options.wait_lock);
  print_sweep_header(sweep, spec, options);
  std::vector<StageOutcome> outcomes;
  run_shared_stages(sweep, options, outcomes);

  SweepTable table;
  for (const SweepAxis& axis : spec.axes) table.axis_keys.push_back(axis.key);
  bool stopped = false;
  for (const PreparedRun& run : sweep.runs) {
    if (stopped) {
      std::cout << fmt::format(
          "run {}/{} {}: not run (an earlier run failed and [sweep].on_failure = \"stop\")\n",
          run.run.index + 1, sweep.runs.size(), run.run.id);
      table.rows.push_back(
          {run.run.id, RunStatus::not_run, "", 0, run.run.value_texts, run.run.value_numbers, {}});
      continue;
    }
    table.rows.push_back(run_one(sweep, run, options, outcomes));
    stopped = table.rows.back().status == RunStatus::failed && !spec.continue_after_failure;
  }
  if (!options.dry_run) finish_sweep(sweep, spec, manifest, table);
  return outcomes;
}

}  // namespace gnssguard
