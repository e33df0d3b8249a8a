// Calling sbatch, squeue, sacct and scancel.
#include "experiment/slurm_commands.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"

extern char** environ;

namespace gnssguard {
namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

std::string one_line(const std::string& text) {
  std::string line = trimmed(text);
  for (char& c : line) c = c == '\n' ? ' ' : c;
  return line;
}

}  // namespace

CapturedOutput run_captured(const std::string& program, const std::vector<std::string>& arguments) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw DataError(program, "", "cannot create a pipe");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  std::vector<std::string> storage = {program};
  storage.insert(storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& argument : storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (spawned != 0) {
    close(pipe_fds[0]);
    throw DataError(program, "", "cannot start it (is it on PATH?)");
  }
  CapturedOutput result;
  char buffer[4096];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n > 0)
      result.output.append(buffer, static_cast<std::size_t>(n));
    else if (errno != EINTR)
      break;
  }
  close(pipe_fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw DataError(program, "", "cannot wait for it");
  }
  result.exit_code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return result;
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const std::filesystem::path candidate = std::filesystem::path(folder.empty() ? "." : folder) / program;
    if (access(candidate.c_str(), X_OK) == 0) return true;
  }
  return false;
}

void require_sbatch(const std::string& manifest) {
  if (!on_path("sbatch")) {
    throw ConfigError(manifest, "--executor slurm",
                      "sbatch is not on PATH: install Slurm's client commands, or start a one-node cluster "
                      "with scripts/slurm-local.sh start");
  }
}

std::string submit_batch_script(const std::string& script) {
  const CapturedOutput result = run_captured("sbatch", {"--parsable", script});
  // --parsable prints "id" or "id;cluster" as its last line; warnings may come before it.
  std::string last_line;
  std::istringstream lines(result.output);
  for (std::string line; std::getline(lines, line);) {
    if (!trimmed(line).empty()) last_line = trimmed(line);
  }
  const std::string id = last_line.substr(0, last_line.find(';'));
  const bool numeric = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
  if (result.exit_code != 0 || !numeric) {
    throw DataError(
        script, "sbatch",
        fmt::format("submission refused (exit {}): {}", result.exit_code, one_line(result.output)));
  }
  return id;
}

std::map<std::string, std::string> queued_job_states() {
  const CapturedOutput result = run_captured("squeue", {"--noheader", "--array", "--me", "--format=%i|%T"});
  if (result.exit_code != 0)
    throw DataError("squeue", "",
                    fmt::format("failed (exit {}): {}", result.exit_code, one_line(result.output)));
  std::map<std::string, std::string> states;
  std::istringstream lines(result.output);
  for (std::string line; std::getline(lines, line);) {
    const auto bar = line.find('|');
    if (bar != std::string::npos) states[trimmed(line.substr(0, bar))] = trimmed(line.substr(bar + 1));
  }
  return states;
}

std::map<std::string, std::string> accounted_job_states(const std::vector<std::string>& job_ids) {
  std::map<std::string, std::string> states;
  if (job_ids.empty() || !on_path("sacct")) return states;
  const CapturedOutput result =
      run_captured("sacct", {"--noheader", "--parsable2", "--allocations", "--format=JobID,State",
                             fmt::format("--jobs={}", fmt::join(job_ids, ","))});
  // Without accounting sacct prints "Slurm accounting storage is disabled" and may still exit 0.
  if (result.exit_code != 0 || result.output.find("disabled") != std::string::npos) return states;
  std::istringstream lines(result.output);
  for (std::string line; std::getline(lines, line);) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    const std::string state = trimmed(line.substr(bar + 1));
    states[trimmed(line.substr(0, bar))] = state.substr(0, state.find(' '));  // "CANCELLED by 0"
  }
  return states;
}

void cancel_jobs(const std::vector<std::string>& job_ids) {
  if (job_ids.empty()) return;
  const CapturedOutput result = run_captured("scancel", job_ids);
  if (result.exit_code != 0)
    throw DataError("scancel", "",
                    fmt::format("failed (exit {}): {}", result.exit_code, one_line(result.output)));
}

}  // namespace gnssguard
