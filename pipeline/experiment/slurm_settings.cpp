// [experiment.slurm] and the --slurm-* overrides.
#include "experiment/slurm_settings.hpp"

namespace gnssguard {

SlurmSettings read_slurm_settings(ManifestSection section) {
  SlurmSettings settings;
  settings.partition = section.string("partition", "");
  settings.time = section.string("time", "");
  settings.cpus = static_cast<int>(section.integer("cpus", settings.cpus, 1, 1024));
  settings.mem = section.string("mem", "");
  settings.account = section.string("account", "");
  settings.max_parallel = static_cast<int>(section.integer("max_parallel", 0, 0, 1000000));
  section.finish();
  return settings;
}

SlurmSettings apply_overrides(SlurmSettings settings, const SlurmOverrides& overrides) {
  if (overrides.partition) settings.partition = *overrides.partition;
  if (overrides.time) settings.time = *overrides.time;
  if (overrides.cpus) settings.cpus = *overrides.cpus;
  if (overrides.mem) settings.mem = *overrides.mem;
  if (overrides.account) settings.account = *overrides.account;
  if (overrides.max_parallel) settings.max_parallel = *overrides.max_parallel;
  return settings;
}

}  // namespace gnssguard
