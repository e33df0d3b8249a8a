// Running stages as child processes, in order, with the up-to-date check.
#include "experiment/driver.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>

#include "core/error.hpp"
#include "experiment/run_lock.hpp"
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

namespace {

/// Blocks SIGINT and SIGTERM (unless the driver ignores them, as a shell's background job does)
/// and SIGCHLD for the life of the object, so they wait to be taken by sigtimedwait rather than
/// kill the driver or run a handler: no handler, so no global state.
class BlockedSignals {
 public:
  BlockedSignals() {
    sigemptyset(&watched_);
    for (int signal_number : {SIGINT, SIGTERM}) {
      struct sigaction current {};
      if (sigaction(signal_number, nullptr, &current) == 0 && current.sa_handler != SIG_IGN)
        sigaddset(&watched_, signal_number);
    }
    sigaddset(&watched_, SIGCHLD);
    pthread_sigmask(SIG_BLOCK, &watched_, &previous_);
  }
  ~BlockedSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  BlockedSignals(const BlockedSignals&) = delete;
  BlockedSignals& operator=(const BlockedSignals&) = delete;

  const sigset_t& watched() const { return watched_; }
  const sigset_t& previous() const { return previous_; }

 private:
  sigset_t watched_;
  sigset_t previous_;
};

}  // namespace

ProgramExit run_program(const std::filesystem::path& program, const std::vector<std::string>& arguments) {
  std::vector<std::string> storage = {program.string()};
  storage.insert(storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& argument : storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const BlockedSignals signals;
  // The stage gets the signal mask the driver had before, so it is interruptible as when run by
  // hand. It stays in the driver's process group: a signal to the group (Ctrl-C, a CI job's
  // SIGKILL) still reaches it directly, and one to the driver alone is passed on below.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setsigmask(&attributes, &signals.previous());
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.c_str(), nullptr, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) throw DataError(program.string(), "", "cannot start the stage executable");
  ProgramExit result;
  int status = 0;
  for (;;) {
    const pid_t ended = waitpid(pid, &status, WNOHANG);
    if (ended == pid) break;
    // ECHILD when SIGCHLD is ignored (the kernel reaps the child itself) fails the same way forever.
    if (ended < 0 && errno != EINTR) {
      throw DataError(program.string(), "",
                      fmt::format("cannot wait for the stage: {}", std::strerror(errno)));
    }
    // SIGCHLD wakes this at once when the stage ends; the timeout is a safety net only.
    const timespec timeout{0, 200'000'000};
    const int signal_number = sigtimedwait(&signals.watched(), nullptr, &timeout);
    if (signal_number == SIGINT || signal_number == SIGTERM) {
      if (result.forwarded_signal == 0) result.forwarded_signal = signal_number;
      kill(pid, signal_number);  // a stage starts no processes of its own
    }
  }
  result.exit_code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return result;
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
  const ProgramExit ended = run_program(program, arguments);
  const int exit_code = ended.exit_code;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (ended.forwarded_signal != 0) {
    throw RunInterrupted(manifest_path.string(), fmt::format("{} (output {})", tag, plan.output.string()),
                         ended.forwarded_signal, exit_code);
  }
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
  const ExperimentSettings settings = read_experiment(manifest, options.overrides);
  const std::vector<StagePlan> plans = plan_experiment(settings);
  check_outputs_outside_data(settings, plans);
  if (options.executor == Executor::slurm) {
    submit_to_slurm(options, manifest);
    return {};
  }
  if (const std::optional<SweepSpec> sweep = read_sweep(manifest))
    return run_sweep(options, manifest, *sweep);  // which takes the lock once its plan is checked
  check_experiment_settings(manifest, settings);  // every stage's settings before the first stage runs
  // After the checks, so a refused manifest leaves no folder behind; a dry run writes nothing, so it
  // needs no lock (and may look at a folder a run is using).
  std::optional<RunLock> lock;
  if (!options.dry_run)
    lock.emplace(settings.run_dir(), options.manifest.string(), settings.seed, options.wait_lock);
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
