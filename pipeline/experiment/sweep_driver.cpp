// The sweep driver: shared stages once, then every run, then the summary table.
#include "experiment/sweep_driver.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>

#include "core/error.hpp"
#include "io/partial_output.hpp"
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

}  // namespace

std::vector<StageOutcome> run_sweep(const DriverOptions& options, const Manifest& manifest, const SweepSpec& spec) {
  const std::vector<SweepRun> runs = expand_sweep(manifest, spec);
  const bool seed_is_axis = std::any_of(spec.axes.begin(), spec.axes.end(), [](const SweepAxis& axis) { return axis.key == "experiment.seed"; });
  if (seed_is_axis && options.overrides.seed) {
    throw ConfigError(manifest.source(), "--seed", "experiment.seed is an axis of this sweep; --seed would override every run's");
  }
  const ExperimentSettings sweep_settings = read_experiment(manifest, options.overrides);

  std::vector<PreparedRun> prepared;
  for (const SweepRun& run : runs) {
    const fs::path manifest_path = sweep_settings.run_dir() / run.id / "manifest.toml";
    Manifest run_manifest = Manifest::parse(run.manifest_text, manifest_path.string());
    ExperimentSettings settings = read_experiment(run_manifest, options.overrides);
    prepared.push_back({run, manifest_path, std::move(run_manifest), std::move(settings), {}});
  }
  std::vector<RunStageSettings> stage_settings;
  for (const PreparedRun& run : prepared) stage_settings.push_back({&run.manifest, run.settings.seed});
  const std::set<std::string> per_run = per_run_stages(prepared.front().settings, stage_settings);
  for (PreparedRun& run : prepared) run.plans = plan_experiment(run.settings, {run.run.id, per_run});

  const std::vector<std::string>& stages = sweep_settings.stages;
  const auto [first, last] = stage_window(stages, options);
  std::vector<std::size_t> shared_steps, run_steps;
  for (std::size_t i = first; i <= last; ++i) (per_run.contains(stages[i]) ? run_steps : shared_steps).push_back(i);
  std::vector<std::string> axis_keys, shared_names, run_names;
  for (const SweepAxis& axis : spec.axes) axis_keys.push_back(axis.key);
  for (const std::string& stage : stages) (per_run.contains(stage) ? run_names : shared_names).push_back(stage);

  std::cout << fmt::format("sweep {}: {} runs ({} over {}): {} -> {}\n", sweep_settings.name, runs.size(),
                           spec.mode == SweepMode::grid ? "grid" : "zip", fmt::join(axis_keys, " x "), options.manifest.string(),
                           sweep_settings.run_dir().string());
  std::cout << fmt::format("shared, run once: {}; per run: {}\n", shared_names.empty() ? "none" : fmt::format("{}", fmt::join(shared_names, " ")),
                           run_names.empty() ? "none" : fmt::format("{}", fmt::join(run_names, " ")))
            << std::flush;

  std::vector<StageOutcome> outcomes;
  // Shared stages read only their own tables, equal in every run, so run 1's manifest serves them.
  const PreparedRun& reference = prepared.front();
  const fs::path shared_manifest = sweep_settings.run_dir() / "shared.toml";
  if (!options.dry_run && !shared_steps.empty()) write_text_file_atomically(shared_manifest, reference.run.manifest_text, "the run manifest");
  for (std::size_t k = 0; k < shared_steps.size(); ++k) {
    const StagePlan& plan = reference.plans[shared_steps[k]];
    const std::string tag = fmt::format("shared [{}/{}] {}", k + 1, shared_steps.size(), plan.stage);
    StageOutcome outcome = run_stage(plan, reference.manifest, shared_manifest, reference.settings.seed, options, tag);
    if (!options.dry_run || outcome.skipped) outcomes.push_back(std::move(outcome));
  }

  SweepTable table;
  table.axis_keys = axis_keys;
  bool stopped = false;
  std::vector<std::string> failed_ids;
  for (const PreparedRun& run : prepared) {
    SweepRow row{run.run.id, "ok", "", run.run.value_texts, run.run.value_numbers, {}};
    const std::string progress = fmt::format("run {}/{}", run.run.index + 1, runs.size());
    if (stopped) {
      std::cout << fmt::format("{} {}: not run (an earlier run failed and [sweep].on_failure = \"stop\")\n", progress, run.run.id);
      row.status = "not_run";
      table.rows.push_back(std::move(row));
      continue;
    }
    std::cout << fmt::format("{} {} -> {}\n", progress, run.run.id, run.manifest_path.parent_path().string()) << std::flush;
    if (!options.dry_run) write_text_file_atomically(run.manifest_path, run.run.manifest_text, "the run manifest");
    for (std::size_t k = 0; k < run_steps.size(); ++k) {
      const StagePlan& plan = run.plans[run_steps[k]];
      const std::string tag = fmt::format("{} [{}/{}] {}", progress, k + 1, run_steps.size(), plan.stage);
      try {
        StageOutcome outcome = run_stage(plan, run.manifest, run.manifest_path, run.settings.seed, options, tag);
        outcome.run_id = run.run.id;
        if (!options.dry_run || outcome.skipped) outcomes.push_back(std::move(outcome));
      } catch (const Error& error) {  // a stage's failure, whatever its exit code (run_stage keeps it)
        std::cout << fmt::format("{} {}: failed at {}: {}\n", progress, run.run.id, plan.stage, error.what()) << std::flush;
        row.status = "failed";
        row.failed_stage = plan.stage;
        failed_ids.push_back(run.run.id);
        stopped = !spec.continue_after_failure;
        break;
      }
    }
    table.rows.push_back(std::move(row));
  }
  if (options.dry_run) return outcomes;

  for (std::size_t r = 0; r < prepared.size(); ++r) {
    if (table.rows[r].status == "ok") table.rows[r].results = read_run_results(prepared[r].plans, current_result_outputs(prepared[r]));
  }
  const fs::path csv = sweep_settings.run_dir() / "sweep.csv";
  const fs::path h5 = sweep_settings.run_dir() / "sweep.h5";
  write_sweep_summary(table, spec, manifest.source(), csv, h5);
  std::cout << fmt::format("summary: {} runs, {} failed -> {}, {}\n", runs.size(), failed_ids.size(), csv.string(), h5.string());
  if (!failed_ids.empty()) {
    throw DataError(manifest.source(), "sweep", fmt::format("{} of {} runs failed ({}); sweep.csv marks them", failed_ids.size(),
                                                            runs.size(), fmt::join(failed_ids, " ")));
  }
  return outcomes;
}

}  // namespace gnssguard
