// Planning a sweep.
#include "experiment/sweep_plan.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "experiment/sweep_layout.hpp"

namespace gnssguard {
namespace fs = std::filesystem;

std::vector<fs::path> current_result_outputs(const PreparedRun& prepared) {
  std::vector<fs::path> outputs;
  for (const StagePlan& plan : prepared.plans) {
    if (plan.stage != "train" && plan.stage != "evaluate" && plan.stage != "detect") continue;
    if (stage_up_to_date(plan, prepared.manifest, prepared.settings.seed)) outputs.push_back(plan.output);
  }
  return outputs;
}

bool run_is_done(const SweepPlan& sweep, const PreparedRun& prepared) {
  for (const StagePlan& plan : prepared.plans) {
    if (sweep.per_run.contains(plan.stage) &&
        !stage_up_to_date(plan, prepared.manifest, prepared.settings.seed))
      return false;
  }
  return true;
}

SweepPlan plan_sweep(const DriverOptions& options, const Manifest& manifest, const SweepSpec& spec) {
  const std::vector<SweepRun> runs = expand_sweep(manifest, spec);
  const bool seed_is_axis = std::any_of(spec.axes.begin(), spec.axes.end(),
                                        [](const SweepAxis& axis) { return axis.key == "experiment.seed"; });
  if (seed_is_axis && options.overrides.seed) {
    throw ConfigError(manifest.source(), "--seed",
                      "experiment.seed is an axis of this sweep; --seed would override every run's");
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
  for (std::size_t i = first; i <= last; ++i)
    (sweep.per_run.contains(stages[i]) ? sweep.run_steps : sweep.shared_steps).push_back(i);
  return sweep;
}

}  // namespace gnssguard
