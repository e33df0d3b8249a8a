// Common command line of every stage and the translation of exceptions into one line + exit code.
#include "stage/stage_main.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <iostream>

#include "core/content_listing.hpp"
#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_registry.hpp"

namespace gnssguard {
namespace {

extern "C" void on_interrupt(int) {
  // Only async-signal-safe calls here. Outputs are written under a temporary name and renamed when
  // complete, so stopping now leaves nothing that looks finished; the temporaries go too.
  remove_open_temporary_files();
  static const char message[] = "interrupted: stopped before writing any output\n";
  const ssize_t ignored = write(STDERR_FILENO, message, sizeof(message) - 1);
  (void)ignored;
  _exit(kExitInterrupted);
}

std::string role_help(const InputRole& role) {
  std::string need = role.required ? "required" : "optional";
  if (!role.optional_with.empty()) need = "required unless " + role.optional_with + " is given";
  if (role.from_data_root) need = "required; default --data-root, else GNSSGUARD_DATA";
  return fmt::format("{} (written by {}; {})", role.file_name, role.writer_stage, need);
}

/// The common options and one option per input role, bound to `arguments`.
void add_common_options(CLI::App& app, const StageRow& row, StageArguments& arguments) {
  app.add_option("--manifest,-m", arguments.manifest,
                 "Experiment manifest (TOML); its [" + row.name +
                     "] table configures this stage. Without it every setting takes its default.");
  for (const InputRole& role : row.inputs) {
    // Options are bound to map nodes, which stay where they are while the map grows; untouched
    // ones are erased after parsing, so `inputs` holds exactly the given roles.
    app.add_option(input_role_option(role), arguments.inputs[role.role], role_help(role))
        ->type_name("PATH")
        ->group("Inputs");
  }
  app.add_option("--out,-o", arguments.output,
                 "Output " + std::string(row.output_is_folder ? "folder" : "file") +
                     " (written under a temporary name, renamed when complete)");
  app.add_option("--threads,-j", arguments.threads, "OpenMP threads (results are identical at any count)")
      ->check(CLI::Range(1, 64));
  app.add_option(
      "--data-root", arguments.data_root,
      "data folder (comma2k19-shaped, or a CSV drive's); overrides GNSSGUARD_DATA and the manifest");
}

/// Drops the roles not given, applies the data-root fallback and rejects a missing required role.
void settle_inputs(const StageRow& row, const CLI::App& app, StageArguments& arguments) {
  for (const InputRole& role : row.inputs) {
    if (app.get_option(input_role_option(role))->count() == 0) arguments.inputs.erase(role.role);
    if (!arguments.inputs.contains(role.role) && role.from_data_root && !arguments.data_root.empty()) {
      arguments.inputs[role.role] = arguments.data_root;
    }
    const bool excused = !role.optional_with.empty() && app.get_option(role.optional_with)->count() > 0;
    if (role.required && !excused && !arguments.inputs.contains(role.role)) {
      const std::string alternative = role.optional_with.empty() ? "" : ", or give " + role.optional_with;
      throw ConfigError("", input_role_option(role),
                        fmt::format("missing required input {} (the output of {}){}", role.file_name,
                                    role.writer_stage, alternative));
    }
  }
}

/// After a stage's run ends well: the listing of what its output holds, beside it (or inside a folder
/// output), so the driver can tell an output edited, truncated or emptied since from one it may reuse.
/// Only where the stage wrote its provenance file (not for synth --calibrate, say).
void record_output_contents(const StageRow& row, const StageArguments& arguments) {
  if (arguments.output.empty()) return;
  const std::filesystem::path provenance_file =
      row.output_is_folder ? arguments.output / (row.name + ".h5") : arguments.output;
  std::error_code error;
  if (!std::filesystem::is_regular_file(provenance_file, error)) return;
  write_text_file_atomically(content_record_path(arguments.output, row.output_is_folder),
                             content_listing(arguments.output), "the output's content record");
}

}  // namespace

int report_current_exception(const std::string& program) {
  try {
    throw;
  } catch (const ConfigError& error) {
    std::cerr << program << ": error: " << error.what() << "\n";
    return kExitConfigError;
  } catch (const DataError& error) {
    std::cerr << program << ": error: " << error.what() << "\n";
    return kExitDataError;
  } catch (const NumericError& error) {
    std::cerr << program << ": error: " << error.what() << "\n";
    return kExitNumericError;
  } catch (const H5::Exception& error) {
    std::cerr << program << ": error: HDF5: " << error.getFuncName() << ": " << error.getDetailMsg() << "\n";
    return kExitDataError;
  } catch (const std::bad_alloc&) {
    std::cerr << program << ": error: out of memory\n";
    return kExitFailure;
  } catch (const std::exception& error) {
    std::cerr << program << ": error: " << error.what() << "\n";
    return kExitFailure;
  }
}

int stage_main(const std::string& stage, int argc, char** argv) {
  const std::string program = "gnssguard-" + stage;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  H5::Exception::dontPrint();

  const StageRow& row = stage_row(stage);
  StageArguments arguments;
  arguments.stage = stage;
  CLI::App app{row.description, program};
  app.option_defaults()->always_capture_default();
  add_common_options(app, row, arguments);
  std::uint64_t seed = 0;
  CLI::Option* seed_option = app.add_option("--seed", seed, "Random seed; overrides [experiment].seed");
  if (row.add_options) row.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& help) {  // --help
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    std::cerr << program << ": error: " << error.what() << " (see " << program << " --help)\n";
    return kExitConfigError;
  }
  if (seed_option->count() > 0) arguments.seed = seed;
  if (arguments.data_root.empty()) {
    if (const char* environment_root = std::getenv("GNSSGUARD_DATA")) arguments.data_root = environment_root;
  }
  omp_set_num_threads(arguments.threads);
  try {
    settle_inputs(row, app, arguments);
    const std::string summary = row.run(arguments, app);
    record_output_contents(row, arguments);
    if (!summary.empty()) std::cout << summary << "\n";
    return kExitOk;
  } catch (...) {
    return report_current_exception(program);
  }
}

}  // namespace gnssguard
