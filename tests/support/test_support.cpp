// Implementation of the test helpers (compiled into each test executable that includes it).
#include "support/test_support.hpp"

#include <H5Cpp.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <stdexcept>

namespace gnssguard::testing {
namespace fs = std::filesystem;

ScratchDir::ScratchDir(const std::string& name) {
  std::random_device device;
  path_ = fs::temp_directory_path() / fmt::format("gnssguard-test-{}-{}-{:08x}", name, getpid(), device());
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code error;
  fs::remove_all(path_, error);
}

fs::path real_data_root() { return fs::path(GNSSGUARD_EXAMPLE_DATA); }

fs::path real_segment_dir() {
  return real_data_root() / "Example_1" / "b0c9d2329ad1606b|2018-08-02--08-34-47" / "40";
}

std::string real_data_missing() {
  std::error_code error;
  if (fs::is_directory(real_segment_dir(), error)) return "";
  return fmt::format("needs the real comma2k19 example segment (data/comma2k19-example); not present at {}",
                     real_segment_dir().string());
}

void copy_real_segment(const fs::path& destination) {
  fs::create_directories(destination.parent_path());
  fs::copy(real_segment_dir(), destination, fs::copy_options::recursive);
  // A checkout may be read-only; tests corrupt their copies, so make them writable.
  for (const auto& entry : fs::recursive_directory_iterator(destination)) {
    fs::permissions(entry.path(), fs::perms::owner_write, fs::perm_options::add);
  }
  fs::permissions(destination, fs::perms::owner_write, fs::perm_options::add);
}

fs::path bmw_data_root() {
  if (const char* env = std::getenv("GNSSGUARD_BMW_DATA"); env && *env) return env;
  return fs::path(GNSSGUARD_SOURCE_DIR) / ".." / "shared" / "data" / "bmw-m235i";
}

LivePartialWriter::LivePartialWriter(const fs::path& output, bool folder) {
  fs::create_directories(output.parent_path());
  int ready[2];
  if (pipe(ready) != 0) throw std::runtime_error("pipe failed");
  const std::string prefix = output.string() + ".partial-";
  const pid_t child = fork();
  if (child == 0) {  // only async-signal-safe calls: the test process may have threads
    close(ready[0]);
    char path[4096];
    snprintf(path, sizeof path, "%s%d", prefix.c_str(), static_cast<int>(getpid()));
    if (folder) mkdir(path, 0777);
    const int held = folder ? open(path, O_RDONLY | O_DIRECTORY) : open(path, O_RDONLY | O_CREAT, 0666);
    const char state = held >= 0 ? '1' : '0';
    if (write(ready[1], &state, 1) != 1) _exit(1);
    for (;;) pause();
  }
  close(ready[1]);
  char state = '0';
  const bool told = child > 0 && read(ready[0], &state, 1) == 1;
  close(ready[0]);
  if (!told || state != '1') {
    if (child > 0) {
      kill(child, SIGKILL);
      waitpid(child, nullptr, 0);
    }
    throw std::runtime_error("the live partial writer did not start: cannot create " + prefix + "<pid>");
  }
  pid_ = child;
  partial_ = prefix + std::to_string(child);
}

LivePartialWriter::~LivePartialWriter() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  std::error_code error;
  if (!partial_.empty()) fs::remove_all(partial_, error);
}

namespace {
std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
}  // namespace

CommandResult run_tool(const std::string& tool, const std::vector<std::string>& arguments) {
  return run_command((fs::path(GNSSGUARD_BIN_DIR) / tool).string(), arguments);
}

CommandResult run_command(const std::string& program, const std::vector<std::string>& arguments) {
  std::string command = shell_quote(program);
  for (const auto& argument : arguments) command += " " + shell_quote(argument);
  command += " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {127, "popen failed"};
  std::array<char, 4096> buffer{};
  std::size_t count = 0;
  while ((count = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), count);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return result;
}

namespace {
herr_t collect_dataset(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (info->type == H5O_TYPE_DATASET)
    static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
  return 0;
}

std::vector<char> raw_bytes(const H5::H5File& file, const std::string& path) {
  H5::DataSet dataset = file.openDataSet(path);
  H5::DataType type = dataset.getDataType();
  const hssize_t count = dataset.getSpace().getSimpleExtentNpoints();
  if (type.getClass() == H5T_STRING) {
    std::vector<char*> strings(static_cast<std::size_t>(count));
    const H5::StrType string_type = dataset.getStrType();
    if (count > 0) dataset.read(strings.data(), string_type);
    std::vector<char> bytes;
    for (char* s : strings) {
      bytes.insert(bytes.end(), s, s + std::char_traits<char>::length(s));
      bytes.push_back('\0');
    }
    if (count > 0)
      H5Dvlen_reclaim(string_type.getId(), dataset.getSpace().getId(), H5P_DEFAULT, strings.data());
    return bytes;
  }
  std::vector<char> bytes(static_cast<std::size_t>(count) * type.getSize());
  if (count > 0) dataset.read(bytes.data(), type);
  return bytes;
}
}  // namespace

std::vector<std::string> dataset_paths(const fs::path& file_path) {
  H5::H5File file(file_path.string(), H5F_ACC_RDONLY);
  std::vector<std::string> paths;
  H5Ovisit(file.getId(), H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &paths);
  std::sort(paths.begin(), paths.end());
  return paths;
}

bool same_datasets(const fs::path& a, const fs::path& b, std::string* difference) {
  const auto paths_a = dataset_paths(a);
  const auto paths_b = dataset_paths(b);
  if (paths_a != paths_b) {
    if (difference) *difference = "different dataset paths";
    return false;
  }
  H5::H5File file_a(a.string(), H5F_ACC_RDONLY);
  H5::H5File file_b(b.string(), H5F_ACC_RDONLY);
  for (const auto& path : paths_a) {
    if (raw_bytes(file_a, path) != raw_bytes(file_b, path)) {
      if (difference) *difference = path;
      return false;
    }
  }
  return true;
}

std::vector<std::string> non_empty_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

}  // namespace gnssguard::testing
