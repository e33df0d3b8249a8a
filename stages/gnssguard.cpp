// gnssguard: the driver. `gnssguard run MANIFEST` runs an experiment, or every run of a sweep when the
// manifest has [sweep] (with --executor slurm, as batch jobs); `gnssguard status|cancel MANIFEST` follow
// and cancel those jobs; `gnssguard <stage> ...` runs one stage executable (git-style), passing the
// arguments through.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "experiment/driver.hpp"
#include "experiment/slurm_executor.hpp"
#include "stage/stage_main.hpp"
#include "stage/stage_registry.hpp"

namespace {
using namespace gnssguard;

/// The options that say which experiment and which of its outputs: run, status and cancel share them.
CLI::Option* add_experiment_options(CLI::App& app, DriverOptions& options, std::uint64_t& seed) {
  app.add_option("manifest", options.manifest, "Experiment manifest (TOML)")->required();
  app.add_option(
      "--data-root", options.overrides.data_root,
      "data folder, comma2k19-shaped or a CSV drive's (else GNSSGUARD_DATA, else [experiment].data_root)");
  app.add_option("--out", options.overrides.runs_dir,
                 "Folder for run outputs (default runs/); files go to <out>/<experiment>/");
  app.add_option("--reports", options.overrides.reports_dir,
                 "Folder for reports (default reports/); the report goes to <reports>/<experiment>/");
  app.add_option("--from", options.from_stage, "First stage to run");
  app.add_option("--until", options.until_stage, "Last stage to run");
  return app.add_option("--seed", seed, "Override [experiment].seed");
}

/// --executor slurm and its resources; each --slurm-* value replaces the same key of [experiment.slurm].
void add_slurm_options(CLI::App& app, DriverOptions& options) {
  std::vector<std::string> executors;
  for (const auto& [name, executor] : executor_names()) executors.push_back(name);
  app.add_option_function<std::string>(
         "--executor", [&options](const std::string& name) { options.executor = executor_names().at(name); },
         "local (child processes, default) or slurm (batch jobs; docs/cluster.md)")
      ->check(CLI::IsMember(executors));
  app.add_option("--slurm-partition", options.slurm.partition,
                 "Slurm partition (else [experiment.slurm].partition, else the default)");
  app.add_option("--slurm-time", options.slurm.time, "Time limit per job, Slurm syntax (e.g. 30, 1:00:00)");
  app.add_option("--slurm-cpus", options.slurm.cpus, "CPUs per job (default 2)")->check(CLI::Range(1, 1024));
  app.add_option("--slurm-mem", options.slurm.mem, "Memory per job (e.g. 4G)");
  app.add_option("--slurm-account", options.slurm.account, "Slurm account to charge");
  app.add_option("--max-parallel", options.slurm.max_parallel,
                 "Sweep runs running at once (--array=0-N%M; default no limit)")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--wait", options.wait,
               "slurm: wait until the jobs end, print progress, exit non-zero naming each failed job");
  app.add_flag("--table-only", options.table_only,
               "Sweep: only write sweep.csv/sweep.h5 from the runs' outputs (the Slurm table job)");
}

/// Parses `gnssguard <command> ...`; returns an exit code when parsing ends the command (--help, error).
std::optional<int> parse(CLI::App& app, int argc, char** argv, DriverOptions& options, std::uint64_t& seed,
                         CLI::Option* seed_option) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? kExitOk : kExitConfigError;
  }
  if (seed_option->count() > 0) options.overrides.seed = seed;
  if (options.overrides.data_root.empty()) {
    if (const char* root = std::getenv("GNSSGUARD_DATA")) options.overrides.data_root = root;
  }
  return std::nullopt;
}

int run_command(int argc, char** argv) {
  DriverOptions options;
  options.bin_dir = executable_dir();
  CLI::App app{
      "Run an experiment manifest: every stage in order, skipping stages whose outputs are up to date.\n"
      "With [sweep], every run of the sweep: stages no axis changes once (shared), the others per run in\n"
      "<out>/<experiment>/<run-id>/, and the table <out>/<experiment>/sweep.csv and sweep.h5.\n"
      "With --executor slurm, the same stages as Slurm batch jobs (sweep runs as a job array).",
      "gnssguard run"};
  std::uint64_t seed = 0;
  CLI::Option* seed_option = add_experiment_options(app, options, seed);
  app.add_flag("--force", options.force, "Re-run stages even when up to date");
  app.add_flag("--dry-run", options.dry_run,
               "Print what would run (for a sweep: every run, its id and stages)");
  app.add_option("--threads,-j", options.threads, "OpenMP threads per stage")->check(CLI::Range(1, 64));
  app.add_flag("--wait-lock", options.wait_lock,
               "If another run holds <out>/<experiment>/ (its lock file), wait for it instead of refusing");
  add_slurm_options(app, options);
  if (const std::optional<int> exit_code = parse(app, argc, argv, options, seed, seed_option))
    return *exit_code;
  try {
    run_experiment(options);
    return kExitOk;
  } catch (const RunFailed& failure) {
    // The stage or job printed why; this line says which, and the exit code is its own.
    std::cerr << "gnssguard run: error: " << failure.what() << "\n";
    return failure.exit_code();
  } catch (...) {
    return report_current_exception("gnssguard run");
  }
}

/// `gnssguard status` and `gnssguard cancel`: the experiment's Slurm jobs.
int jobs_command(const std::string& command, int argc, char** argv) {
  DriverOptions options;
  options.bin_dir = executable_dir();
  CLI::App app{
      command == "status"
          ? "Each stage (each run's stages, for a sweep) done, queued, running or failed (with its log),\n"
            "from the outputs' provenance, the jobs' outcome records, squeue and, where it answers, sacct."
          : "Cancel the Slurm jobs of this experiment that are still queued or running.",
      "gnssguard " + command};
  std::uint64_t seed = 0;
  CLI::Option* seed_option = add_experiment_options(app, options, seed);
  if (const std::optional<int> exit_code = parse(app, argc, argv, options, seed, seed_option))
    return *exit_code;
  try {
    return command == "status" ? print_experiment_status(options) : cancel_experiment(options);
  } catch (...) {
    return report_current_exception("gnssguard " + command);
  }
}

void print_usage() {
  std::cout
      << "gnssguard: GNSS spoofing detection from a vehicle's own sensors (Dasgupta et al., TRB 2021, and "
         "beyond)\n\n"
         "Usage:\n"
         "  gnssguard run MANIFEST [--data-root DIR] [--out DIR] [--reports DIR] [--from S] [--until S] "
         "[--force] [--dry-run] [--threads N] [--wait-lock]\n"
         "      [--executor slurm [--slurm-partition P] [--slurm-time T] [--slurm-cpus N] [--slurm-mem M] "
         "[--slurm-account A]\n"
         "       [--max-parallel N] [--wait]]    an experiment, or every run of a sweep ([sweep] in the "
         "manifest)\n"
         "  gnssguard status MANIFEST [--out DIR] each stage done, queued, running or failed (Slurm jobs: "
         "docs/cluster.md)\n"
         "  gnssguard cancel MANIFEST [--out DIR] cancel the experiment's queued and running Slurm jobs\n"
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
  if (command == "status" || command == "cancel") return jobs_command(command, argc - 1, argv + 1);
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
