// Running an experiment manifest with the driver (optionally as a process that the test can kill)
// and comparing two runs output by output: the datasets of every .h5 file and the bytes of every
// .npy file (the synthetic data tree). Shared by the crash-safety and reproducibility tests.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

extern char** environ;

namespace gnssguard::testing {

namespace fs = std::filesystem;

/// experiments/paper.toml with its relative route paths made absolute, so it runs from any folder.
inline fs::path paper_manifest(const fs::path& folder) {
  std::ifstream in(fs::path(GNSSGUARD_SOURCE_DIR) / "experiments/paper.toml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string manifest = std::regex_replace(text.str(), std::regex("data/routes/"),
                                                  (fs::path(GNSSGUARD_SOURCE_DIR) / "data/routes/").string());
  const fs::path path = folder / "paper.toml";
  std::ofstream(path) << manifest;
  return path;
}

inline std::vector<std::string> run_arguments(const fs::path& manifest, const fs::path& out, int threads) {
  return {"run",       manifest.string(),          "--out",     (out / "runs").string(),
          "--reports", (out / "reports").string(), "--threads", std::to_string(threads)};
}

/// A gnssguard executable as a child process in its own process group (so that a kill of the
/// driver reaches the stage it is running too, as a killed CI job's does), output to `log`.
class ToolProcess {
 public:
  ToolProcess(const std::string& tool, const std::vector<std::string>& arguments, const fs::path& log) {
    std::vector<std::string> storage = {(fs::path(GNSSGUARD_BIN_DIR) / tool).string()};
    storage.insert(storage.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (auto& argument : storage) argv.push_back(argument.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    if (posix_spawn(&pid_, argv[0], &files, &attributes, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attributes);
  }
  ~ToolProcess() {
    if (pid_ > 0 && !waited_) {
      kill(-pid_, SIGKILL);
      wait();
    }
  }
  ToolProcess(const ToolProcess&) = delete;
  ToolProcess& operator=(const ToolProcess&) = delete;

  bool started() const { return pid_ > 0; }
  void signal_group(int signal_number) const { kill(-pid_, signal_number); }
  /// To the process alone (a driver, say), not the stages in its group.
  void signal_process(int signal_number) const { kill(pid_, signal_number); }
  /// Waits for the process; returns its exit code, or 128 + the signal that ended it.
  int wait() {
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0) {
    }
    waited_ = true;
    // Stages a driver started are in the same group: wait until none is left writing.
    while (kill(-pid_, 0) == 0) usleep(10'000);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  bool waited_ = false;
};

/// Files below `root` that hold results (.h5, .npy), relative to it and sorted.
inline std::vector<fs::path> result_files(const fs::path& root) {
  std::vector<fs::path> files;
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(root, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const std::string extension = it->path().extension().string();
    const std::string name = it->path().filename().string();
    if (it->is_regular_file() && name.find(".partial") == std::string::npos &&
        (extension == ".h5" || name == "t" || name == "value")) {
      files.push_back(fs::relative(it->path(), root));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline bool same_bytes(const fs::path& a, const fs::path& b) {
  std::ifstream first(a, std::ios::binary), second(b, std::ios::binary);
  return std::equal(std::istreambuf_iterator<char>(first), std::istreambuf_iterator<char>(),
                    std::istreambuf_iterator<char>(second), std::istreambuf_iterator<char>());
}

/// One line per difference between two run folders: a file only in one, or different contents
/// (datasets for .h5, whose provenance attributes hold creation times; bytes otherwise).
inline std::vector<std::string> run_differences(const fs::path& a, const fs::path& b) {
  std::vector<std::string> differences;
  const std::vector<fs::path> files_a = result_files(a), files_b = result_files(b);
  if (files_a != files_b) differences.push_back(a.string() + " and " + b.string() + " hold different files");
  for (const fs::path& file : files_a) {
    if (!fs::exists(b / file)) continue;
    std::string difference;
    const bool same = file.extension() == ".h5" ? same_datasets(a / file, b / file, &difference)
                                                : same_bytes(a / file, b / file);
    if (!same)
      differences.push_back(file.string() + ": " + (difference.empty() ? "bytes differ" : difference));
  }
  return differences;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gnssguard::testing
