#include "io/partial_output.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <limits>

#include "core/error.hpp"

namespace gnssguard {

std::filesystem::path partial_output_path(const std::filesystem::path& output) {
  std::filesystem::path partial = output;
  partial += fmt::format(".partial-{}", getpid());
  return partial;
}

void remove_abandoned_partial_outputs(const std::filesystem::path& output) {
  std::error_code error;
  const std::filesystem::path folder = output.has_parent_path() ? output.parent_path() : ".";
  const std::string prefix = output.filename().string() + ".partial-";
  for (auto it = std::filesystem::directory_iterator(folder, error); !error && it != std::filesystem::directory_iterator();
       it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.empty() || pid_text.size() > 10 || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long long pid_value = std::stoll(pid_text);
    if (pid_value > std::numeric_limits<pid_t>::max()) continue;
    const auto pid = static_cast<pid_t>(pid_value);
    // kill(pid, 0) fails with ESRCH only when no such process exists.
    if (pid != getpid() && kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove_all(it->path(), ignored);
    }
  }
}

void write_text_file_atomically(const std::filesystem::path& path, std::string_view text, std::string_view what) {
  std::error_code error;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), error);
  const std::filesystem::path partial = partial_output_path(path);
  {
    std::ofstream out(partial, std::ios::binary);
    out << text;
    out.close();
    if (!out) {  // a full disk: renaming the cut-off file into place would look like a whole one
      std::filesystem::remove(partial, error);
      throw DataError(path.string(), "", fmt::format("cannot write {}: writing {} failed", what, partial.string()));
    }
  }
  std::filesystem::rename(partial, path, error);
  if (error) throw DataError(path.string(), "", fmt::format("cannot write {}: {}", what, error.message()));
}

}  // namespace gnssguard
