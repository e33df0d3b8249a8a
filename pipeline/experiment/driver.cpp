// Running stages as child processes, in order, with the up-to-date check.
#include "experiment/driver.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>

#include "core/error.hpp"
#include "experiment/slurm_executor.hpp"
#include "experiment/stage_settings_check.hpp"
#include "experiment/sweep.hpp"
#include "experiment/sweep_driver.hpp"

extern char** environ;

namespace gnssguard {

std::filesystem::path executable_dir() {
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::current_path() : self.parent_path();
}

int run_program(const std::filesystem::path& program, const std::vector<std::string>& arguments) {
  std::vector<std::string> storage = {program.string()};
  storage.insert(storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& argument : storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    throw DataError(program.string(), "", "cannot start the stage executable");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    // A signal arriving while we wait is the one reason to wait again; anything else (ECHILD when
    // SIGCHLD is ignored, say) will fail the same way forever.
    if (errno != EINTR) {
      throw DataError(program.string(), "",
                      fmt::format("cannot wait for the stage: {}", std::strerror(errno)));
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

const std::map<std::string, Executor>& executor_names() {
  static const std::map<std::string, Executor> names = {{"local", Executor::local},
                                                        {"slurm", Executor::slurm}};
  return names;
}

namespace {

std::size_t stage_position(const std::vector<std::string>& stages, const std::string& stage,
                           const std::string& flag, const std::string& manifest) {
  const auto it = std::find(stages.begin(), stages.end(), stage);
  if (it != stages.end()) return static_cast<std::size_t>(it - stages.begin());
  throw ConfigError(
      manifest, flag,
      fmt::format("\"{}\" is not a stage of this experiment ({})", stage, fmt::join(stages, ", ")));
}

}  // namespace

std::pair<std::size_t, std::size_t> stage_window(const std::vector<std::string>& stages,
                                                 const DriverOptions& options) {
  const std::string manifest = options.manifest.string();
  const std::size_t first =
      options.from_stage.empty() ? 0 : stage_position(stages, options.from_stage, "--from", manifest);
  const std::size_t last = options.until_stage.empty()
                               ? stages.size() - 1
                               : stage_position(stages, options.until_stage, "--until", manifest);
  if (first > last) {
    throw ConfigError(
        manifest, "--from",
        fmt::format("\"{}\" comes after --until \"{}\"", options.from_stage, options.until_stage));
  }
  return {first, last};
}

StageOutcome run_stage(const StagePlan& plan, const Manifest& manifest,
                       const std::filesystem::path& manifest_path, std::uint64_t seed,
                       const DriverOptions& options, const std::string& tag) {
  if (!options.force && stage_up_to_date(plan, manifest, seed)) {
    std::cout << fmt::format("{}: up to date ({})\n", tag, plan.output.string()) << std::flush;
    return {plan.stage, "", true, 0.0};
  }
  const std::filesystem::path program = options.bin_dir / ("gnssguard-" + plan.stage);
  const std::vector<std::string> arguments = stage_command_line(plan, manifest_path, seed, options.threads);
  if (options.dry_run) {
    std::cout << fmt::format("{}: would run {} {}\n", tag, program.string(), fmt::join(arguments, " "));
    return {plan.stage, "", false, 0.0};
  }
  std::cout << fmt::format("{}: running\n", tag) << std::flush;
  const auto start = std::chrono::steady_clock::now();
  const int exit_code = run_program(program, arguments);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (exit_code != 0) {
    throw StageFailed(manifest_path.string(), plan.stage, exit_code, seconds);
  }
  std::cout << fmt::format("{}: done in {:.1f} s\n", tag, seconds) << std::flush;
  return {plan.stage, "", false, seconds};
}

std::vector<StageOutcome> run_experiment(const DriverOptions& options) {
  // Before anything is read or written.
  if (options.executor == Executor::slurm) require_sbatch(options.manifest.string());
  const Manifest manifest = Manifest::load(options.manifest);
  if (options.table_only) {
    const std::optional<SweepSpec> sweep = read_sweep(manifest);
    if (!sweep) throw ConfigError(options.manifest.string(), "--table-only", "the manifest has no [sweep]");
    write_sweep_table_from_records(options, manifest, *sweep);
    return {};
  }
  if (options.executor == Executor::slurm) {
    submit_to_slurm(options, manifest);
    return {};
  }
  if (const std::optional<SweepSpec> sweep = read_sweep(manifest))
    return run_sweep(options, manifest, *sweep);
  const ExperimentSettings settings = read_experiment(manifest, options.overrides);
  check_experiment_settings(manifest, settings);  // every stage's settings before the first stage runs
  const std::vector<StagePlan> plans = plan_experiment(settings);
  const auto [first, last] = stage_window(settings.stages, options);

  std::cout << fmt::format("experiment {} (seed {}): {} -> {}\n", settings.name, settings.seed,
                           options.manifest.string(), settings.run_dir().string());
  std::vector<StageOutcome> outcomes;
  for (std::size_t i = first; i <= last; ++i) {
    const std::string tag = fmt::format("[{}/{}] {}", i + 1, plans.size(), plans[i].stage);
    StageOutcome outcome = run_stage(plans[i], manifest, options.manifest, settings.seed, options, tag);
    if (!options.dry_run || outcome.skipped) outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

}  // namespace gnssguard
