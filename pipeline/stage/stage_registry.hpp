// The stage registry: one row per stage, in pipeline order, saying what the stage reads (named input
// roles, each the output of a writer stage) and what it writes. The driver plans an experiment from
// these rows, every stage executable builds its command line from its row, and the sweep checks
// manifests against them; no other file lists the stages. What each stage does (its option parser
// and run function) is in stage/stage_commands.hpp, row for row, kept apart so that planning an
// experiment does not link every domain library.
#pragma once

#include <string>
#include <vector>

namespace gnssguard {

/// One named input of a stage: `--<role> PATH` on its command line.
struct InputRole {
  std::string role;          ///< "model": the option --model
  std::string file_name;     ///< "model.h5": the writer's output (a folder name for synth)
  std::string writer_stage;  ///< "train": the stage whose output it is
  bool required = true;      ///< else it may be left out
  std::string optional_with;  ///< an option ("--trace") whose presence makes a required role optional
  bool may_be_missing = false;   ///< a given path that does not exist is noted, not an error (report)
  bool from_data_root = false;   ///< when not given: --data-root / GNSSGUARD_DATA (ingest's data folder)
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
};

/// Every stage, in pipeline order (a stage's writer stages come before it).
const std::vector<StageRow>& stage_rows();
/// The row of `stage`; a ConfigError naming the known stages when there is none.
const StageRow& stage_row(const std::string& stage);
/// The stages' names, in pipeline order.
const std::vector<std::string>& all_stage_names();
/// "--model": the command-line option of an input role (the stage mains and the driver both use it).
std::string input_role_option(const InputRole& role);

}  // namespace gnssguard
