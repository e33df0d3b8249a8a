// Common command line of every stage and the translation of exceptions into one line + exit code.
#include "core/stage_main.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <H5Cpp.h>
#include <csignal>
#include <cstdlib>
#include <iostream>

#include "core/error.hpp"
#include "io/hdf5_writer.hpp"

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

int stage_main(const std::string& stage, const std::string& description, int argc, char** argv,
               const std::function<void(CLI::App&)>& add_options,
               const std::function<void(const StageArguments&)>& run) {
  const std::string program = "gnssguard-" + stage;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  H5::Exception::dontPrint();

  StageArguments arguments;
  arguments.stage = stage;
  CLI::App app{description, program};
  app.option_defaults()->always_capture_default();
  app.add_option("--manifest,-m", arguments.manifest, "Experiment manifest (TOML); its [" + stage +
                 "] table configures this stage. Without it every setting takes its default.");
  app.add_option("--in,-i", arguments.inputs, "Input file(s) or folder, in the order this stage documents");
  app.add_option("--out,-o", arguments.output, "Output file (written under a temporary name, renamed when complete)");
  app.add_option("--threads,-j", arguments.threads, "OpenMP threads (results are identical at any count)")
      ->check(CLI::Range(1, 64));
  std::uint64_t seed = 0;
  CLI::Option* seed_option = app.add_option("--seed", seed, "Random seed; overrides [experiment].seed");
  app.add_option("--data-root", arguments.data_root,
                 "comma2k19-shaped data folder; overrides GNSSGUARD_DATA and the manifest");
  if (add_options) add_options(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? kExitOk : kExitConfigError;
  }
  if (seed_option->count() > 0) arguments.seed = seed;
  if (arguments.data_root.empty()) {
    if (const char* environment_root = std::getenv("GNSSGUARD_DATA")) arguments.data_root = environment_root;
  }
  omp_set_num_threads(arguments.threads);

  try {
    run(arguments);
    return kExitOk;
  } catch (...) {
    return report_current_exception(program);
  }
}

}  // namespace gnssguard
