// --table-only: a sweep's table from its runs' outputs and the Slurm outcome records.
#include <fmt/format.h>

#include "experiment/slurm_executor.hpp"
#include "experiment/sweep_driver.hpp"

namespace gnssguard {

void write_sweep_table_from_records(const DriverOptions& options, const Manifest& manifest,
                                    const SweepSpec& spec) {
  const SweepPlan sweep = plan_sweep(options, manifest, spec);
  const std::vector<JobEntry> entries = read_job_table(slurm_folder(sweep.settings.run_dir()));
  SweepTable table;
  for (const SweepAxis& axis : spec.axes) table.axis_keys.push_back(axis.key);
  for (const PreparedRun& run : sweep.runs) {
    SweepRow row{run.run.id, RunStatus::ok, "", 0, run.run.value_texts, run.run.value_numbers, {}};
    if (!run_is_done(sweep, run)) {
      row.status = RunStatus::not_run;
      // The run's newest array task says how it ended; a record of exit 0 with outputs that do not
      // match (the manifest changed since) is not a result either.
      for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
        if (it->run_id != run.run.id) continue;
        if (const std::optional<OutcomeRecord> record = read_outcome(*it); record && record->exit_code != 0) {
          row.status = RunStatus::failed;
          row.failed_stage = record->stage;
          row.exit_code = record->exit_code;
        }
        break;
      }
    }
    table.rows.push_back(std::move(row));
  }
  write_sweep_table(sweep, spec, manifest, table);
}

}  // namespace gnssguard
