// [experiment.slurm] and the --slurm-* overrides.
#include "experiment/slurm_settings.hpp"

#include <fmt/format.h>

#include <limits>
#include <string_view>

#include "core/error.hpp"

namespace gnssguard {
namespace {

void check_range(const std::string& manifest_file, std::string_view key, int value, int min, int max) {
  if (value < min || value > max) {
    throw ConfigError(manifest_file, fmt::format("experiment.slurm.{}", key),
                      fmt::format("{} is outside [{}, {}]", value, min, max));
  }
}

}  // namespace

void SlurmSettings::validate(const std::string& manifest_file) const {
  check_range(manifest_file, "cpus", cpus, 1, 1024);
  check_range(manifest_file, "max_parallel", max_parallel, 0, 1000000);
}

SlurmSettings read_slurm_settings(ManifestSection section) {
  SlurmSettings settings;
  settings.partition = section.string("partition", "");
  settings.time = section.string("time", "");
  // Types here, ranges in validate().
  constexpr long long kIntMin = std::numeric_limits<int>::min();
  constexpr long long kIntMax = std::numeric_limits<int>::max();
  settings.cpus = static_cast<int>(section.integer("cpus", settings.cpus, kIntMin, kIntMax));
  settings.mem = section.string("mem", "");
  settings.account = section.string("account", "");
  settings.max_parallel = static_cast<int>(section.integer("max_parallel", 0, kIntMin, kIntMax));
  section.finish();
  try {
    settings.validate(section.file());
  } catch (const ConfigError& error) {
    // Name the key with the line that set it, as the manifest's own checks do.
    const std::string_view key =
        std::string_view(error.dataset()).substr(std::string_view("experiment.slurm.").size());
    throw ConfigError(error.file(), section.key_name(key), error.reason());
  }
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
