// The Slurm resources of an experiment's jobs: the optional [experiment.slurm] table of a manifest,
// overridden key by key by `gnssguard run --slurm-*` (the command line wins). They only choose
// where and how long jobs run, so they are not part of any stage's provenance.
#pragma once

#include <optional>
#include <string>

#include "core/manifest.hpp"

namespace gnssguard {

struct SlurmSettings {
  std::string partition;  ///< --partition; empty: the cluster's default partition
  std::string time;     ///< --time per job, Slurm's syntax ("30", "1:00:00", "1-0"); empty: partition default
  int cpus = 2;         ///< --cpus-per-task
  std::string mem;      ///< --mem per job ("4G"); empty: cluster default
  std::string account;  ///< --account; empty: the user's default
  int max_parallel = 0;  ///< array tasks running at once (--array=0-N%max_parallel); 0: no limit

  /// ConfigError(manifest_file, "experiment.slurm.<key>", "<value> is outside [min, max]") for a
  /// value Slurm would refuse; read_slurm_settings calls it.
  void validate(const std::string& manifest_file) const;
};

/// Values given on the command line; each one replaces the manifest's.
struct SlurmOverrides {
  std::optional<std::string> partition, time, mem, account;
  std::optional<int> cpus, max_parallel;
};

/// Reads [experiment.slurm] (keys partition, time, cpus, mem, account, max_parallel); unknown keys
/// are errors. An absent table gives the defaults.
SlurmSettings read_slurm_settings(ManifestSection section);

/// `settings` with every given override applied.
SlurmSettings apply_overrides(SlurmSettings settings, const SlurmOverrides& overrides);

}  // namespace gnssguard
