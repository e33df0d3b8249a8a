// A full disk under every HDF5 writer (issue 21, case 1): each stage whose output cannot be written
// exits 3 with one line naming that output, prints no HDF5 error stack, and leaves no partial file.
// Two ways to fill the disk: a file-size limit on the stage's process (setrlimit, so writes past it
// fail with EFBIG; runs anywhere), and a small tmpfs nearly filled (needs the right to mount).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "bad_values_corpus.hpp"

namespace gnssguard::testing {
namespace {

const std::vector<std::string>& hdf5_stages() {
  static const std::vector<std::string> stages = {"ingest",   "align",         "label", "train",
                                                  "evaluate", "attack-inject", "detect"};
  return stages;
}

/// Runs a stage executable in a child whose files may not grow past `limit_bytes` (the soft limit,
/// as `ulimit -S -f` sets it), with SIGXFSZ ignored so that a write past it fails with EFBIG.
CommandResult run_with_file_size_limit(const BadValueRun& run, rlim_t limit_bytes) {
  const std::string program = (fs::path(GNSSGUARD_BIN_DIR) / run.tool).string();
  std::vector<std::string> words = {program};
  words.insert(words.end(), run.arguments.begin(), run.arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  int output[2];
  if (pipe(output) != 0) return {127, "pipe failed"};
  const pid_t child = fork();
  if (child == 0) {  // only async-signal-safe calls until exec
    signal(SIGXFSZ, SIG_IGN);
    rlimit limit{};
    getrlimit(RLIMIT_FSIZE, &limit);
    limit.rlim_cur = limit_bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
    dup2(output[1], STDOUT_FILENO);
    dup2(output[1], STDERR_FILENO);
    close(output[0]);
    close(output[1]);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(output[1]);
  CommandResult result;
  char buffer[4096];
  for (ssize_t count; (count = read(output[0], buffer, sizeof buffer)) > 0;)
    result.output.append(buffer, count);
  close(output[0]);
  int status = 0;
  waitpid(child, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

/// What every failed write must look like: exit 3, one line naming the output, no HDF5 stack, and
/// nothing left in the output's folder.
void expect_one_clean_failure(const BadValueRun& run, const CommandResult& result) {
  EXPECT_EQ(result.exit_code, 3) << result.output;
  const std::vector<std::string> lines = non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_EQ(lines[0].rfind(run.tool + ": error: " + run.output.string() + ": ", 0), 0u) << lines[0];
  for (const char* stack_text : {"HDF5-DIAG", "H5Dclose failed", "#000", "DataSet::"}) {
    EXPECT_EQ(result.output.find(stack_text), std::string::npos) << result.output;
  }
  EXPECT_FALSE(fs::exists(run.output));
  for (const auto& entry : fs::directory_iterator(run.output.parent_path())) {
    ADD_FAILURE() << "left behind: " << entry.path();
  }
}

class FullDisk : public GoodRunSuite<FullDisk> {
 public:
  static std::string scratch_label() { return "full disk"; }
  /// Every stage that writes an HDF5 file.
  static std::vector<std::string> good_run_stages() {
    return {"ingest", "align", "label", "train", "evaluate", "attack-inject", "detect"};
  }

 protected:
  static std::uintmax_t good_size(const std::string& stage) {
    return fs::file_size(good_.file(stage_row(stage).output_name));
  }
};

// Room for the first few kB (the first dataset's data fails) and for half the output (a later
// dataset, or the flush at commit, fails).
TEST_F(FullDisk, EveryWriterPastAFileSizeLimitFailsWithOneLineNamingItsOutput) {
  for (const std::string& stage : hdf5_stages()) {
    for (const rlim_t limit : {rlim_t{4096}, static_cast<rlim_t>(good_size(stage) / 2)}) {
      SCOPED_TRACE(stage + " with a file-size limit of " + std::to_string(limit) + " bytes");
      const fs::path out = scratch_->path() / ("limit " + std::to_string(limit)) / stage;
      fs::create_directories(out);
      const BadValueRun run = bad_value_run(stage, good_, manifest_, out);
      expect_one_clean_failure(run, run_with_file_size_limit(run, limit));
    }
  }
}

/// A tmpfs of 3 MB mounted on a folder of the scratch dir, unmounted when the object goes.
class SmallTmpfs {
 public:
  explicit SmallTmpfs(const fs::path& folder) : folder_(folder) {
    fs::create_directories(folder_);
    mounted_ =
        geteuid() == 0 &&
        run_command("mount", {"-t", "tmpfs", "-o", "size=3m", "tmpfs", folder_.string()}).exit_code == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) run_command("umount", {folder_.string()});
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  bool mounted() const { return mounted_; }

  /// Fills the file system with one file until `free_bytes` are left (to the page).
  void leave_free(std::uintmax_t free_bytes) const {
    fs::remove(folder_ / "filler");
    struct statvfs space {};
    statvfs(folder_.c_str(), &space);
    const std::uintmax_t available = static_cast<std::uintmax_t>(space.f_bavail) * space.f_frsize;
    std::ofstream filler(folder_ / "filler", std::ios::binary);
    const std::string block(4096, '\0');
    for (std::uintmax_t written = 0; written + free_bytes + block.size() <= available;
         written += block.size())
      filler.write(block.data(), static_cast<std::streamsize>(block.size()));
  }

 private:
  fs::path folder_;
  bool mounted_ = false;
};

TEST_F(FullDisk, EveryWriterOnANearlyFullTmpfsFailsWithOneLineNamingItsOutput) {
  const SmallTmpfs tmpfs(scratch_->path() / "tmpfs");
  if (!tmpfs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)";
  for (const std::string& stage : hdf5_stages()) {
    const std::uintmax_t free_bytes = std::min<std::uintmax_t>(good_size(stage) / 2, 1u << 20);
    SCOPED_TRACE(stage + " with " + std::to_string(free_bytes) + " bytes free");
    const fs::path out = scratch_->path() / "tmpfs" / stage;
    fs::create_directories(out);
    tmpfs.leave_free(free_bytes);
    const BadValueRun run = bad_value_run(stage, good_, manifest_, out);
    expect_one_clean_failure(run, run_tool(run.tool, run.arguments));
    fs::remove_all(out);
  }
}

}  // namespace
}  // namespace gnssguard::testing
