// An experiment: the [experiment] table of a manifest and the plan of stages it implies, with the
// input and output file of each, derived from the stage registry's rows (stage/stage_registry.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "experiment/slurm_settings.hpp"
#include "stage/stage_registry.hpp"

namespace gnssguard {

struct ExperimentSettings {
  std::string name = "experiment";          ///< [experiment].name; outputs go to <runs_dir>/<name>/
  std::uint64_t seed = 1;                   ///< [experiment].seed, overridden by --seed
  std::vector<std::string> stages;          ///< [experiment].stages, in pipeline order
  std::filesystem::path data_root;          ///< input tree for ingest, unless synth runs first
  std::filesystem::path runs_dir = "runs";  ///< --out of the driver
  std::filesystem::path reports_dir = "reports";
  std::filesystem::path manifest_path;
  SlurmSettings slurm;  ///< [experiment.slurm]: resources of the jobs under --executor slurm
  /// Some [[attack-inject.scenario]] draws its onsets (`onsets = N`): only then does attack-inject
  /// read label.h5, so only then is it planned as its input (a label sweep leaves it shared).
  bool drawn_onsets = false;

  std::filesystem::path run_dir() const { return runs_dir / name; }
  /// Every setting checked; the first bad one is a ConfigError naming manifest_path and its key
  /// ("experiment.stages").
  void validate() const;
};

struct ExperimentOverrides {
  std::optional<std::uint64_t> seed;
  std::filesystem::path data_root;  ///< --data-root, else GNSSGUARD_DATA
  std::filesystem::path runs_dir;
  std::filesystem::path reports_dir;  ///< --reports; else [experiment].reports_dir, else reports/
};

/// Reads [experiment] and checks that every top-level table is a known stage (unknown ones are errors).
/// Relative data roots in the manifest are taken relative to the working directory.
ExperimentSettings read_experiment(const Manifest& manifest, const ExperimentOverrides& overrides);

/// One input of a planned stage: its role (the --<role> option) and the file.
struct PlannedInput {
  std::string role;
  std::filesystem::path path;
};

/// One stage's place in an experiment: what it reads and what it writes.
struct StagePlan {
  std::string stage;
  std::vector<PlannedInput> inputs;                        ///< every role of the stage's row, in row order
  std::filesystem::path output;                            ///< an .h5 file, or a folder for synth and report
  std::filesystem::path provenance_file() const;           ///< where its provenance is stored
  std::vector<std::filesystem::path> input_paths() const;  ///< in row order, as the provenance lists them
};

/// Where one run of a sweep puts its outputs. Stages in `per_run_stages` write into
/// <run_dir>/<run_id>/ (the report into <reports_dir>/<name>/<run_id>/); every other stage's output
/// stays in <run_dir>/, shared by all runs, and the per-run stages read it from there.
struct RunLayout {
  std::string run_id;  ///< empty for a plain experiment: everything in <run_dir>/
  std::set<std::string> per_run_stages;

  std::filesystem::path run_folder(const ExperimentSettings& settings) const {
    return settings.run_dir() / run_id;
  }
};

/// The stages of `settings` with their inputs and outputs; each input is read from the folder of the
/// stage that writes it (a file no listed stage writes is expected in <run_dir>/).
std::vector<StagePlan> plan_experiment(const ExperimentSettings& settings, const RunLayout& layout = {});

/// A ConfigError (exit 2) when a stage's output would land inside a data folder another stage reads
/// (--out or --reports inside the data root): the data's fingerprint would change with every run.
void check_outputs_outside_data(const ExperimentSettings& settings, const std::vector<StagePlan>& plans);

/// The stage's command line for `plan` (without the program): --manifest, --seed, --threads, --out
/// and --<role> PATH per input. The driver, the sweep driver and any other executor call stages
/// with it, so a stage runs the same wherever it runs.
std::vector<std::string> stage_command_line(const StagePlan& plan, const std::filesystem::path& manifest_path,
                                            std::uint64_t seed, int threads);

/// True when `plan`'s output exists, its recorded provenance equals the expected one and its content
/// record (core/content_listing.hpp) still matches what it holds.
bool stage_up_to_date(const StagePlan& plan, const Manifest& manifest, std::uint64_t seed);

}  // namespace gnssguard
