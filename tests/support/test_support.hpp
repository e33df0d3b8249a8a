// Shared helpers for tests: scratch folders, the real comma2k19 segment, running stage executables
// with captured output, and comparing HDF5 files dataset by dataset.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

/// First line of every test (or SetUpTestSuite) that reads the real segment: skips it with one clear
/// message when the segment is missing (a checkout without data/comma2k19-example), instead of
/// failing on a missing file.
#define GNSSGUARD_SKIP_WITHOUT_REAL_DATA()                                                 \
  do {                                                                                     \
    if (const std::string why = ::gnssguard::testing::real_data_missing(); !why.empty()) { \
      GTEST_SKIP() << why;                                                                 \
    }                                                                                      \
  } while (false)

namespace gnssguard::testing {

/// A fresh folder under the system temp dir, removed when the object goes away.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& child) const { return path_ / child; }

 private:
  std::filesystem::path path_;
};

/// data/comma2k19-example, the real segment shipped in the repository (the data root holding
/// Example_1/, laid out as the comma2k19 download is).
std::filesystem::path real_data_root();
/// Why a test that reads the real segment cannot run ("needs ... not present at <path>"), or ""
/// when the segment is there. Tests call it through GNSSGUARD_SKIP_WITHOUT_REAL_DATA().
std::string real_data_missing();
/// The one real segment folder.
std::filesystem::path real_segment_dir();
/// Copies the real segment to `destination` (a segment folder path, created with its parents).
void copy_real_segment(const std::filesystem::path& destination);

/// The BMW M235i drive, which the repository does not hold: GNSSGUARD_BMW_DATA when set, else
/// shared/data/bmw-m235i in the folder above the source tree. Tests that read it skip, naming the
/// folder they miss, when it is not there.
std::filesystem::path bmw_data_root();

struct CommandResult {
  int exit_code = 0;
  std::string output;  ///< stdout and stderr together
};
/// Runs a gnssguard executable from the build's bin folder (e.g. "gnssguard-ingest") with a shell.
CommandResult run_tool(const std::string& tool, const std::vector<std::string>& arguments);
/// Runs any program (a path, or a name found on PATH) with a shell, capturing its output.
CommandResult run_command(const std::string& program, const std::vector<std::string>& arguments);

/// Every dataset path in an HDF5 file, sorted.
std::vector<std::string> dataset_paths(const std::filesystem::path& file);
/// True when both files hold the same datasets with the same raw bytes (attributes aside).
bool same_datasets(const std::filesystem::path& a, const std::filesystem::path& b,
                   std::string* difference = nullptr);

/// A child process that holds `<output>.partial-<its pid>` open from creating it, as a live writer
/// does (io/atomic_output.hpp): a folder when `folder`, else an empty file. The child is killed and
/// the partial removed when the object goes.
class LivePartialWriter {
 public:
  LivePartialWriter(const std::filesystem::path& output, bool folder);
  ~LivePartialWriter();
  LivePartialWriter(const LivePartialWriter&) = delete;
  LivePartialWriter& operator=(const LivePartialWriter&) = delete;
  const std::filesystem::path& partial() const { return partial_; }

 private:
  int pid_ = -1;
  std::filesystem::path partial_;
};

/// Lines of `text` that are not empty.
std::vector<std::string> non_empty_lines(const std::string& text);

}  // namespace gnssguard::testing
