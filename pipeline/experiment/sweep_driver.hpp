// Running a sweep: the shared stages once (runs/<experiment>/), then each run's own stages in
// runs/<experiment>/<run-id>/ with the run's manifest written there, then the summary table
// runs/<experiment>/sweep.csv and sweep.h5. Every stage is skipped when its output is up to date,
// so re-running a finished sweep runs nothing and a grown sweep runs only its new runs.
#pragma once

#include <vector>

#include "core/manifest.hpp"
#include "experiment/driver.hpp"
#include "experiment/sweep.hpp"
#include "experiment/sweep_plan.hpp"
#include "experiment/sweep_summary.hpp"

namespace gnssguard {

/// Runs the sweep of `manifest` (loaded from options.manifest). A failing run is reported and marked
/// failed in the table with its stage and exit code; the others run unless [sweep].on_failure =
/// "stop". When any run failed, the table is still written and then StageFailed carries the first
/// failed run's exit code. A failing shared stage stops the sweep (no run could use it).
std::vector<StageOutcome> run_sweep(const DriverOptions& options, const Manifest& manifest,
                                    const SweepSpec& spec);

/// Reads each "ok" row's results from the run's current outputs, writes sweep.csv and sweep.h5,
/// prints the summary line and returns the ids of the failed runs.
std::vector<std::string> write_sweep_table(const SweepPlan& sweep, const SweepSpec& spec,
                                           const Manifest& manifest, SweepTable& table);

}  // namespace gnssguard
