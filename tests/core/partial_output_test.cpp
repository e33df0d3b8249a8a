// Text outputs written through a partial name: the whole file or an error, never a cut-off file.
#include "io/partial_output.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TextFileAtomically, ReplacesTheFileWholeAndLeavesNoPartial) {
  testing::ScratchDir dir("partial output");
  const auto path = dir / "new folder/sweep.csv";
  write_text_file_atomically(path, "old\n", "the sweep table");
  write_text_file_atomically(path, "run,status\na,ok\n", "the sweep table");
  EXPECT_EQ(read_text(path), "run,status\na,ok\n");
  EXPECT_FALSE(std::filesystem::exists(partial_output_path(path)));
}

// A full disk, made with the partial name pointing at /dev/full: the old file stays as it was.
TEST(TextFileAtomically, AFailedWriteKeepsTheOldFileAndNamesIt) {
  testing::ScratchDir dir("partial output");
  const auto path = dir / "sweep.csv";
  write_text_file_atomically(path, "old\n", "the sweep table");
  std::filesystem::create_symlink("/dev/full", partial_output_path(path));
  try {
    write_text_file_atomically(path, std::string(1 << 16, 'x'), "the sweep table");
    ADD_FAILURE() << "no error for a write to /dev/full";
  } catch (const DataError& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(std::string(error.what()).find("cannot write the sweep table"), std::string::npos) << error.what();
  }
  // Checked first: reading a path renamed from the /dev/full link would never end.
  ASSERT_FALSE(std::filesystem::is_symlink(path)) << "the failed partial was renamed into place";
  EXPECT_EQ(read_text(path), "old\n");
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(partial_output_path(path))));
}

}  // namespace
}  // namespace gnssguard
