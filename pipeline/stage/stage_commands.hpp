// The functions of each stage's registry row (stage/stage_registry.hpp): its manifest option parser
// (used by the stage and by the pre-check of runs and sweeps), its extra command-line options, and
// its run function, which returns the one-line summary the stage's main prints. One run file per
// stage (stage/run_<stage>_stage.cpp), each a thin call into the domain library.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "core/manifest.hpp"
#include "stage/stage_main.hpp"

namespace gnssguard {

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
