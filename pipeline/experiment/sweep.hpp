// Sweeps: the [sweep] table of a manifest expands list or grid axes over any stage's manifest key
// (including seeds) into runs, each with its own complete manifest. Every expanded run is checked
// by the stages' own option parsers before anything runs, and an error names the axis and its line.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/manifest.hpp"

namespace gnssguard {

enum class SweepMode {
  grid,  ///< every combination of the axes' values; the first axis varies slowest
  zip,   ///< run k takes value k of every axis (all axes have the same length)
};

struct SweepAxis {
  std::string key;       ///< dotted manifest key, e.g. "train.hidden_units" or "train.search.max_trials"
  std::string key_name;  ///< for messages: sweep.axes."train.hidden_units" (line 12)
  toml::array values;    ///< one manifest value per step of the axis (a value may itself be an array)
  std::vector<std::string> value_texts;  ///< [sweep.labels] for this axis, else each value written compactly
};

struct SweepSpec {
  SweepMode mode = SweepMode::grid;
  bool continue_after_failure = true;  ///< [sweep].on_failure = "continue" (default) or "stop"
  std::vector<SweepAxis> axes;         ///< in the order they are written in the manifest

  /// Every axis has distinct value texts (they name the runs) and zip axes have one length: else a
  /// ConfigError(manifest_file, the axis's key_name, reason). read_sweep calls it.
  void validate(const std::string& manifest_file) const;
};

struct SweepRun {
  std::size_t index = 0;  ///< 0-based; shown as run index+1 of N
  std::string id;         ///< folder name: "train.hidden_units=50,train.seed=2" (or "run-0003" when too long)
  std::vector<std::string> value_texts;              ///< per axis
  std::vector<std::optional<double>> value_numbers;  ///< per axis, for a scalar numeric value
  std::string manifest_text;  ///< the whole manifest of this run: the sweep's, [sweep] removed, axis keys set
};

/// Reads [sweep]; nullopt when the manifest has none. Keys: mode, on_failure, axes, labels.
/// An axis must be a non-empty array under a table of a stage (or experiment.seed).
std::optional<SweepSpec> read_sweep(const Manifest& manifest);

/// The runs of the sweep, in order, each checked: its [experiment] table and every stage it runs are
/// read by the stages' own parsers, and a mistake in an axis value (unknown key, wrong type, out of
/// range) is a ConfigError naming the axis key, its line and the run. An axis over a stage that the
/// experiment does not run is an error too (it would only repeat one run).
std::vector<SweepRun> expand_sweep(const Manifest& manifest, const SweepSpec& spec);

/// "20", "0.001", "mae", "64+32" (an array's elements joined by '+'), as used in run ids and tables.
std::string sweep_value_text(const toml::node& value);

}  // namespace gnssguard
