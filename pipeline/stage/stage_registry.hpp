// The stage registry: one row per stage, in pipeline order, saying what the stage reads (named input
// roles, each the output of a writer stage), what it writes, and what it does (its help text, its
// manifest option parser, its extra options and its run function, declared in
// stage/stage_commands.hpp). The driver plans an experiment from these rows, every stage executable
// builds its command line from its row, and runs and sweeps check manifests with them; no other
// file lists the stages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "stage/stage_main.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace gnssguard {

/// Reads the stage's manifest table with the stage's own parser; throws its ConfigError.
using CheckSettingsFunction = void (*)(ManifestSection& section, std::uint64_t seed);
/// Adds options beyond the common ones and the input roles.
using AddOptionsFunction = void (*)(CLI::App& app);
/// Runs the stage on parsed arguments (`app` holds the values of the options add_options added);
/// returns the one-line summary the stage's main prints.
using RunStageFunction = std::string (*)(const StageArguments& arguments, const CLI::App& app);

/// One named input of a stage: `--<role> PATH` on its command line.
struct InputRole {
  std::string role;             ///< "model": the option --model
  std::string file_name;        ///< "model.h5": the writer's output (a folder name for synth)
  std::string writer_stage;     ///< "train": the stage whose output it is
  bool required = true;         ///< else it may be left out
  std::string optional_with;    ///< an option ("--trace") whose presence makes a required role optional
  bool may_be_missing = false;  ///< a given path that does not exist is noted, not an error (report)
  bool from_data_root = false;  ///< when not given: --data-root / GNSSGUARD_DATA (ingest's data folder)
  bool only_for_drawn_onsets = false;  ///< planned only when a scenario draws onsets (attack-inject's label)
};

/// Where a stage's output goes in an experiment.
enum class OutputPlace {
  run_folder,     ///< <runs>/<experiment>/[<run-id>/]
  report_folder,  ///< <reports>/<experiment>/[<run-id>/]
};

struct StageRow {
  std::string name;  ///< "detect": the executable gnssguard-detect and the manifest table [detect]
  std::vector<InputRole> inputs;  ///< in the order their fingerprints enter the provenance
  std::string output_name;        ///< "detect.h5"; for a folder output, the folder's name
  bool output_is_folder = false;  ///< synth and report: the provenance is <folder>/<name>.h5
  OutputPlace output_place = OutputPlace::run_folder;
  std::string description;  ///< the first lines of --help (the input roles are listed after it)
  CheckSettingsFunction check_settings = nullptr;
  AddOptionsFunction add_options = nullptr;  ///< may be null
  RunStageFunction run = nullptr;
};

/// Every stage, in pipeline order (a stage's writer stages come before it).
const std::vector<StageRow>& stage_rows();
/// The row of `stage`; a ConfigError naming the known stages when there is none (the one
/// unknown-stage message; `source` is the file or option that named it, "" for none).
const StageRow& stage_row(const std::string& stage, const std::string& source = "");
/// "\"allign\" is not a stage; the stages are synth, ingest, ...": the one message for a name that
/// is no stage, wherever it was named.
std::string not_a_stage_reason(const std::string& stage);
/// The stages' names, in pipeline order.
const std::vector<std::string>& all_stage_names();
/// "--model": the command-line option of an input role (the stage mains and the driver both use it).
std::string input_role_option(const InputRole& role);

}  // namespace gnssguard
