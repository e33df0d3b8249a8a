// The sweep driver: shared stages once, then every run, then the summary table.
#include "experiment/sweep_driver.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "experiment/sweep_layout.hpp"
#include "experiment/sweep_summary.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

/// One run ready to go: its manifest (as the stages will read it from its folder) and its plan.
struct PreparedRun {
  SweepRun run;
  fs::path manifest_path;
  Manifest manifest;
  ExperimentSettings settings;
  std::vector<StagePlan> plans;
};

/// The sweep's runs with their manifests and plans, and the steps (positions in the stage list,
/// within --from/--until) that run once, shared, and those that run per run.
struct SweepPlan {
  ExperimentSettings settings;  ///< of the sweep's own manifest: its folder and stage list
  std::vector<PreparedRun> runs;
  std::set<std::string> per_run;
  std::vector<std::size_t> shared_steps;
  std::vector<std::size_t> run_steps;
};

/// The outputs of train, evaluate and detect whose provenance matches the run: the only ones its
/// table row may be read from.
std::vector<fs::path> current_result_outputs(const PreparedRun& prepared) {
  std::vector<fs::path> outputs;
  for (const StagePlan& plan : prepared.plans) {
    if (plan.stage != "train" && plan.stage != "evaluate" && plan.stage != "detect") continue;
    if (stage_up_to_date(plan, prepared.manifest, prepared.settings.seed)) outputs.push_back(plan.output);
  }
  return outputs;
}

SweepPlan plan_sweep(const DriverOptions& options, const Manifest& manifest, const SweepSpec& spec) {
  const std::vector<SweepRun> runs = expand_sweep(manifest, spec);
  const bool seed_is_axis = std::any_of(spec.axes.begin(), spec.axes.end(), [](const SweepAxis& axis) { return axis.key == "experiment.seed"; });
  if (seed_is_axis && options.overrides.seed) {
    throw ConfigError(manifest.source(), "--seed", "experiment.seed is an axis of this sweep; --seed would override every run's");
  }
  SweepPlan sweep{read_experiment(manifest, options.overrides), {}, {}, {}, {}};
  for (const SweepRun& run : runs) {
    const fs::path manifest_path = sweep.settings.run_dir() / run.id / "manifest.toml";
    Manifest run_manifest = Manifest::parse(run.manifest_text, manifest_path.string());
    ExperimentSettings settings = read_experiment(run_manifest, options.overrides);
    sweep.runs.push_back({run, manifest_path, std::move(run_manifest), std::move(settings), {}});
  }
  std::vector<RunStageSettings> stage_settings;
  for (const PreparedRun& run : sweep.runs) stage_settings.push_back({&run.manifest, run.settings.seed});
  sweep.per_run = per_run_stages(sweep.runs.front().settings, stage_settings);
  for (PreparedRun& run : sweep.runs) run.plans = plan_experiment(run.settings, {run.run.id, sweep.per_run});
  const std::vector<std::string>& stages = sweep.settings.stages;
  const auto [first, last] = stage_window(stages, options);
  for (std::size_t i = first; i <= last; ++i) (sweep.per_run.contains(stages[i]) ? sweep.run_steps : sweep.shared_steps).push_back(i);
  return sweep;
}

void print_sweep_header(const SweepPlan& sweep, const SweepSpec& spec, const DriverOptions& options) {
  std::vector<std::string> axis_keys, shared_names, run_names;
  for (const SweepAxis& axis : spec.axes) axis_keys.push_back(axis.key);
  for (const std::string& stage : sweep.settings.stages) (sweep.per_run.contains(stage) ? run_names : shared_names).push_back(stage);
  std::cout << fmt::format("sweep {}: {} runs ({} over {}): {} -> {}\n", sweep.settings.name, sweep.runs.size(),
                           spec.mode == SweepMode::grid ? "grid" : "zip", fmt::join(axis_keys, " x "), options.manifest.string(),
                           sweep.settings.run_dir().string());
  std::cout << fmt::format("shared, run once: {}; per run: {}\n", shared_names.empty() ? "none" : fmt::format("{}", fmt::join(shared_names, " ")),
                           run_names.empty() ? "none" : fmt::format("{}", fmt::join(run_names, " ")))
            << std::flush;
}

/// Shared stages read only their own tables, equal in every run, so run 1's manifest serves them.
/// A failing shared stage stops the sweep (StageFailed): no run could use its output.
void run_shared_stages(const SweepPlan& sweep, const DriverOptions& options, std::vector<StageOutcome>& outcomes) {
  const PreparedRun& reference = sweep.runs.front();
  const fs::path shared_manifest = sweep.settings.run_dir() / "shared.toml";
  if (!options.dry_run && !sweep.shared_steps.empty()) write_text_file_atomically(shared_manifest, reference.run.manifest_text, "the run manifest");
  for (std::size_t k = 0; k < sweep.shared_steps.size(); ++k) {
    const StagePlan& plan = reference.plans[sweep.shared_steps[k]];
    const std::string tag = fmt::format("shared [{}/{}] {}", k + 1, sweep.shared_steps.size(), plan.stage);
    StageOutcome outcome = run_stage(plan, reference.manifest, shared_manifest, reference.settings.seed, options, tag);
    if (!options.dry_run || outcome.skipped) outcomes.push_back(std::move(outcome));
  }
}

/// Runs one run's own stages; a failing stage ends the run and is recorded in its row with the
/// stage's exit code.
SweepRow run_one(const SweepPlan& sweep, const PreparedRun& run, const DriverOptions& options, std::vector<StageOutcome>& outcomes) {
  SweepRow row{run.run.id, "ok", "", 0, run.run.value_texts, run.run.value_numbers, {}};
  const std::string progress = fmt::format("run {}/{}", run.run.index + 1, sweep.runs.size());
  std::cout << fmt::format("{} {} -> {}\n", progress, run.run.id, run.manifest_path.parent_path().string()) << std::flush;
  if (!options.dry_run) write_text_file_atomically(run.manifest_path, run.run.manifest_text, "the run manifest");
  for (std::size_t k = 0; k < sweep.run_steps.size(); ++k) {
    const StagePlan& plan = run.plans[sweep.run_steps[k]];
    const std::string tag = fmt::format("{} [{}/{}] {}", progress, k + 1, sweep.run_steps.size(), plan.stage);
    try {
      StageOutcome outcome = run_stage(plan, run.manifest, run.manifest_path, run.settings.seed, options, tag);
      outcome.run_id = run.run.id;
      if (!options.dry_run || outcome.skipped) outcomes.push_back(std::move(outcome));
    } catch (const StageFailed& failure) {
      std::cout << fmt::format("{} {}: failed at {} (exit {}): {}\n", progress, run.run.id, plan.stage, failure.exit_code(),
                               failure.what()) << std::flush;
      row.status = "failed";
      row.failed_stage = plan.stage;
      row.exit_code = failure.exit_code();
      break;
    }
  }
  return row;
}

/// Writes sweep.csv and sweep.h5; when runs failed, then throws StageFailed with the first failed
/// run's exit code, so `gnssguard run` exits as that stage did.
void finish_sweep(const SweepPlan& sweep, const SweepSpec& spec, const Manifest& manifest, SweepTable& table) {
  for (std::size_t r = 0; r < sweep.runs.size(); ++r) {
    if (table.rows[r].status == "ok") table.rows[r].results = read_run_results(sweep.runs[r].plans, current_result_outputs(sweep.runs[r]));
  }
  const fs::path csv = sweep.settings.run_dir() / "sweep.csv";
  const fs::path h5 = sweep.settings.run_dir() / "sweep.h5";
  write_sweep_summary(table, spec, manifest.source(), csv, h5);
  std::vector<std::string> failed_ids;
  const SweepRow* first_failure = nullptr;
  for (const SweepRow& row : table.rows) {
    if (row.status != "failed") continue;
    failed_ids.push_back(row.run_id);
    if (!first_failure) first_failure = &row;
  }
  std::cout << fmt::format("summary: {} runs, {} failed -> {}, {}\n", sweep.runs.size(), failed_ids.size(), csv.string(), h5.string());
  if (first_failure) {
    std::cerr << fmt::format("gnssguard run: {} of {} runs failed ({}); sweep.csv marks them\n", failed_ids.size(),
                             sweep.runs.size(), fmt::join(failed_ids, " "));
    throw StageFailed(manifest.source(), first_failure->failed_stage, first_failure->exit_code, 0.0);
  }
}

}  // namespace

std::vector<StageOutcome> run_sweep(const DriverOptions& options, const Manifest& manifest, const SweepSpec& spec) {
  const SweepPlan sweep = plan_sweep(options, manifest, spec);
  print_sweep_header(sweep, spec, options);
  std::vector<StageOutcome> outcomes;
  run_shared_stages(sweep, options, outcomes);

  SweepTable table;
  for (const SweepAxis& axis : spec.axes) table.axis_keys.push_back(axis.key);
  bool stopped = false;
  for (const PreparedRun& run : sweep.runs) {
    if (stopped) {
      std::cout << fmt::format("run {}/{} {}: not run (an earlier run failed and [sweep].on_failure = \"stop\")\n",
                               run.run.index + 1, sweep.runs.size(), run.run.id);
      table.rows.push_back({run.run.id, "not_run", "", 0, run.run.value_texts, run.run.value_numbers, {}});
      continue;
    }
    table.rows.push_back(run_one(sweep, run, options, outcomes));
    stopped = table.rows.back().status == "failed" && !spec.continue_after_failure;
  }
  if (!options.dry_run) finish_sweep(sweep, spec, manifest, table);
  return outcomes;
}

}  // namespace gnssguard
