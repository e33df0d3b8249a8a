// A sweep's plan: every run with its manifest (as the stages read it from the run's folder) and its
// stage plans, and which stage positions run once, shared, and which per run. The local sweep
// driver, the Slurm executor and `gnssguard status` all plan a sweep with it.
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "experiment/driver.hpp"
#include "experiment/sweep.hpp"

namespace gnssguard {

struct PreparedRun {
  SweepRun run;
  std::filesystem::path manifest_path;
  Manifest manifest;
  ExperimentSettings settings;
  std::vector<StagePlan> plans;
};

struct SweepPlan {
  ExperimentSettings settings;  ///< of the sweep's own manifest: its folder and stage list
  std::vector<PreparedRun> runs;
  std::set<std::string> per_run;
  std::vector<std::size_t> shared_steps;  ///< within --from/--until
  std::vector<std::size_t> run_steps;     ///< within --from/--until

  /// runs/<experiment>/shared.toml: the manifest the shared stages read (run 1's; they are equal).
  std::filesystem::path shared_manifest() const { return settings.run_dir() / "shared.toml"; }
};

SweepPlan plan_sweep(const DriverOptions& options, const Manifest& manifest, const SweepSpec& spec);

/// The outputs of train, evaluate and detect whose provenance matches the run: the only ones its
/// table row may be read from.
std::vector<std::filesystem::path> current_result_outputs(const PreparedRun& prepared);

/// True when every per-run stage of `prepared` (the whole stage list, not only --from/--until) is up to date.
bool run_is_done(const SweepPlan& sweep, const PreparedRun& prepared);

}  // namespace gnssguard
