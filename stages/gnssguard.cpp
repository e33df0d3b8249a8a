// gnssguard: the driver. `gnssguard run MANIFEST` runs an experiment, or every run of a sweep when the
// manifest has [sweep]; `gnssguard <stage> ...` runs one stage executable (git-style), passing the
// arguments through.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "stage/stage_main.hpp"
#include "stage/stage_registry.hpp"
#include "experiment/driver.hpp"

namespace {

int run_command(int argc, char** argv) {
  using namespace gnssguard;
  DriverOptions options;
  options.bin_dir = executable_dir();
  CLI::App app{"Run an experiment manifest: every stage in order, skipping stages whose outputs are up to date.\n"
               "With [sweep], every run of the sweep: stages no axis changes once (shared), the others per run in\n"
               "<out>/<experiment>/<run-id>/, and the table <out>/<experiment>/sweep.csv and sweep.h5.",
               "gnssguard run"};
  app.add_option("manifest", options.manifest, "Experiment manifest (TOML)")->required();
  app.add_option("--data-root", options.overrides.data_root, "comma2k19-shaped data folder (else GNSSGUARD_DATA, else [experiment].data_root)");
  app.add_option("--out", options.overrides.runs_dir, "Folder for run outputs (default runs/); files go to <out>/<experiment>/");
  app.add_option("--reports", options.overrides.reports_dir, "Folder for reports (default reports/); the report goes to <reports>/<experiment>/");
  app.add_option("--from", options.from_stage, "First stage to run");
  app.add_option("--until", options.until_stage, "Last stage to run");
  app.add_flag("--force", options.force, "Re-run stages even when up to date");
  app.add_flag("--dry-run", options.dry_run, "Print what would run (for a sweep: every run, its id and stages)");
  app.add_option("--threads,-j", options.threads, "OpenMP threads per stage")->check(CLI::Range(1, 64));
  std::uint64_t seed = 0;
  CLI::Option* seed_option = app.add_option("--seed", seed, "Override [experiment].seed");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? kExitOk : kExitConfigError;
  }
  if (seed_option->count() > 0) options.overrides.seed = seed;
  if (options.overrides.data_root.empty()) {
    if (const char* root = std::getenv("GNSSGUARD_DATA")) options.overrides.data_root = root;
  }
  try {
    run_experiment(options);
    return kExitOk;
  } catch (const StageFailed& failure) {
    // The stage printed why; this line says which stage, and the exit code is the stage's own.
    std::cerr << "gnssguard run: error: " << failure.what() << "\n";
    return failure.exit_code();
  } catch (...) {
    return report_current_exception("gnssguard run");
  }
}

void print_usage() {
  std::cout << "gnssguard: GNSS spoofing detection from a vehicle's own sensors (Dasgupta et al., TRB 2021, and beyond)\n\n"
               "Usage:\n"
               "  gnssguard run MANIFEST [--data-root DIR] [--out DIR] [--reports DIR] [--from S] [--until S] [--force] [--dry-run] [--threads N]\n"
               "                                          an experiment, or every run of a sweep ([sweep] in the manifest)\n"
               "  gnssguard <stage> [stage options]      run one stage; see gnssguard <stage> --help\n\n"
               "Stages, in order: "
            << fmt::format("{}", fmt::join(gnssguard::all_stage_names(), " ")) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    print_usage();
    return argc < 2 ? gnssguard::kExitConfigError : gnssguard::kExitOk;
  }
  const std::string command = argv[1];
  if (command == "run") return run_command(argc - 1, argv + 1);
  const std::filesystem::path program = gnssguard::executable_dir() / ("gnssguard-" + command);
  std::error_code error;
  if (!std::filesystem::exists(program, error)) {
    std::cerr << fmt::format("gnssguard: error: unknown command \"{}\" (no {})\n", command, program.string());
    print_usage();
    return gnssguard::kExitConfigError;
  }
  std::vector<char*> arguments(argv + 1, argv + argc);
  std::string program_name = program.string();
  arguments[0] = program_name.data();
  arguments.push_back(nullptr);
  execv(program.c_str(), arguments.data());
  std::cerr << fmt::format("gnssguard: error: cannot run {}\n", program.string());
  return gnssguard::kExitFailure;
}
