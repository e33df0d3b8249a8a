// Shared or per run, decided stage by stage in pipeline order (a stage's inputs come from earlier stages).
#include "experiment/sweep_layout.hpp"

#include <algorithm>

namespace gnssguard {

std::set<std::string> per_run_stages(const ExperimentSettings& settings,
                                     const std::vector<RunStageSettings>& runs) {
  std::set<std::string> per_run;
  if (runs.empty()) return per_run;
  std::vector<std::filesystem::path> per_run_outputs;
  for (const StagePlan& plan : plan_experiment(settings)) {
    const std::string first_text = stage_settings_text(runs.front().manifest, plan.stage);
    const bool settings_vary = std::any_of(runs.begin(), runs.end(), [&](const RunStageSettings& run) {
      return run.seed != runs.front().seed || stage_settings_text(run.manifest, plan.stage) != first_text;
    });
    const bool reads_per_run_output =
        std::any_of(plan.inputs.begin(), plan.inputs.end(), [&](const PlannedInput& input) {
          return std::find(per_run_outputs.begin(), per_run_outputs.end(), input.path) !=
                 per_run_outputs.end();
        });
    if (settings_vary || reads_per_run_output) {
      per_run.insert(plan.stage);
      per_run_outputs.push_back(plan.output);
    }
  }
  return per_run;
}

}  // namespace gnssguard
