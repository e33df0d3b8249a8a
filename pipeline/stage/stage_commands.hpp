// What each stage of the registry (stage/stage_registry.hpp) does: its help text, its manifest
// option parser (used by the stage and by the sweep's pre-check), its extra command-line options,
// and its run function, which returns the one-line summary the stage's main prints. One run file
// per stage (stage/run_<stage>_stage.cpp), each a thin call into the domain library.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "stage/stage_main.hpp"

namespace gnssguard {

struct StageCommand {
  std::string stage;        ///< the row's name
  std::string description;  ///< the first lines of --help (the input roles are listed after it)
  /// Reads the stage's manifest table with the stage's own parser; throws its ConfigError.
  void (*check_settings)(ManifestSection& section, std::uint64_t seed) = nullptr;
  /// Adds options beyond the common ones and the input roles (may be null).
  void (*add_options)(CLI::App& app) = nullptr;
  /// Runs the stage on parsed arguments; `app` holds the values of the options add_options added.
  std::string (*run)(const StageArguments& arguments, const CLI::App& app) = nullptr;
};

/// One command per registry row, in the same order.
const std::vector<StageCommand>& stage_commands();
/// The command of `stage`; a ConfigError when there is none.
const StageCommand& stage_command(const std::string& stage);

/// The value of an option added by a stage's add_options, when it was given.
template <typename T>
std::optional<T> given_option(const CLI::App& app, const std::string& name) {
  const CLI::Option* option = app.get_option(name);
  if (option->count() == 0) return std::nullopt;
  return option->as<T>();
}

// The stages' functions, each pair in stage/run_<stage>_stage.cpp.
void check_synth_settings(ManifestSection& section, std::uint64_t seed);
void add_synth_options(CLI::App& app);
std::string run_synth_stage(const StageArguments& arguments, const CLI::App& app);
void check_ingest_settings(ManifestSection& section, std::uint64_t seed);
std::string run_ingest_stage(const StageArguments& arguments, const CLI::App& app);
void check_align_settings(ManifestSection& section, std::uint64_t seed);
std::string run_align_stage(const StageArguments& arguments, const CLI::App& app);
void check_label_settings(ManifestSection& section, std::uint64_t seed);
std::string run_label_stage(const StageArguments& arguments, const CLI::App& app);
void check_train_settings(ManifestSection& section, std::uint64_t seed);
std::string run_train_stage(const StageArguments& arguments, const CLI::App& app);
void check_evaluate_settings(ManifestSection& section, std::uint64_t seed);
std::string run_evaluate_stage(const StageArguments& arguments, const CLI::App& app);
void check_attack_inject_settings(ManifestSection& section, std::uint64_t seed);
std::string run_attack_inject_stage(const StageArguments& arguments, const CLI::App& app);
void check_detect_settings(ManifestSection& section, std::uint64_t seed);
void add_detect_options(CLI::App& app);
std::string run_detect_stage(const StageArguments& arguments, const CLI::App& app);
void check_report_settings(ManifestSection& section, std::uint64_t seed);
std::string run_report_stage(const StageArguments& arguments, const CLI::App& app);

}  // namespace gnssguard
