// The durability layer: outputs are written at their partial name and renamed into place, so a
// reader sees the whole output or the old one; an interrupt or a failure leaves no partial behind.
#include "io/atomic_output.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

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
    EXPECT_NE(std::string(error.what()).find("cannot write the sweep table"), std::string::npos)
        << error.what();
  }
  // Checked first: reading a path renamed from the /dev/full link would never end.
  ASSERT_FALSE(std::filesystem::is_symlink(path)) << "the failed partial was renamed into place";
  EXPECT_EQ(read_text(path), "old\n");
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(partial_output_path(path))));
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(PartialFile, DestroyedUncommittedRemovesItsPartialAndLeavesTheOutputAlone) {
  testing::ScratchDir dir("atomic output");
  const auto output = dir / "x.h5";
  write_file(output, "old");
  {
    PartialFile partial(output);
    EXPECT_EQ(partial.path(), partial_output_path(output));
    write_file(partial.path(), "half a file");
  }
  EXPECT_FALSE(std::filesystem::exists(partial_output_path(output)));
  EXPECT_EQ(read_text(output), "old");
}

TEST(PartialFile, CommitRenamesThePartialIntoPlace) {
  testing::ScratchDir dir("atomic output");
  const auto output = dir / "x.h5";
  {
    PartialFile partial(output);
    write_file(partial.path(), "whole");
    partial.commit();
  }
  EXPECT_EQ(read_text(output), "whole");
  EXPECT_FALSE(std::filesystem::exists(partial_output_path(output)));
}

// A folder in the output's place cannot be replaced by a file: the rename fails.
TEST(PartialFile, AFailedRenameNamesTheOutputAndRemovesThePartial) {
  testing::ScratchDir dir("atomic output");
  const auto output = dir / "x.h5";
  std::filesystem::create_directories(output);
  write_file(output / "kept", "");
  try {
    PartialFile partial(output);
    write_file(partial.path(), "whole");
    partial.commit();
    ADD_FAILURE() << "no error for a rename onto a folder";
  } catch (const DataError& error) {
    EXPECT_EQ(error.file(), output.string());
  }
  EXPECT_FALSE(std::filesystem::exists(partial_output_path(output)));
  EXPECT_TRUE(std::filesystem::exists(output / "kept"));
}

// What the SIGINT handler does: every open partial file goes, a committed output stays. A stage has
// one or two outputs open at a time; the registry must hold all of kMaxOpenTemporaryFiles.
TEST(OpenTemporaryFiles, RemovesEveryOpenPartialUpToTheRegistrySizeAndNoCommittedOutput) {
  testing::ScratchDir dir("atomic output");
  {
    PartialFile committed(dir / "done.h5");
    write_file(committed.path(), "whole");
    committed.commit();
  }
  std::vector<std::unique_ptr<PartialFile>> open;
  for (std::size_t i = 0; i < kMaxOpenTemporaryFiles; ++i) {
    open.push_back(std::make_unique<PartialFile>(dir / fmt::format("out{}.npy", i)));
    write_file(open.back()->path(), "half");
  }
  remove_open_temporary_files();
  for (const auto& partial : open) EXPECT_FALSE(std::filesystem::exists(partial->path())) << partial->path();
  EXPECT_EQ(read_text(dir / "done.h5"), "whole");
}

// pid 2^30 cannot exist (Linux pid_max is at most 2^22); a live writer holds its folder open.
TEST(PartialFolder, CommitSwapsWithTheOldFolderAndRemovesKilledWritersFolders) {
  testing::ScratchDir dir("atomic output");
  const auto output = dir / "report";
  std::filesystem::create_directories(output);
  write_file(output / "index.html", "old");
  const auto abandoned = output.string() + ".partial-1073741824";
  std::filesystem::create_directories(abandoned);
  const testing::LivePartialWriter live(output, true);
  {
    PartialFolder partial(output);
    EXPECT_FALSE(std::filesystem::exists(abandoned));
    EXPECT_TRUE(std::filesystem::exists(live.partial()));
    write_text_file_atomically(partial.path() / "index.html", "new", "the HTML report");
    partial.commit();
  }
  EXPECT_EQ(read_text(output / "index.html"), "new");
  EXPECT_FALSE(std::filesystem::exists(partial_output_path(output)));
}

TEST(PartialFolder, DestroyedUncommittedRemovesItsFolderAndKeepsTheOldOne) {
  testing::ScratchDir dir("atomic output");
  const auto output = dir / "tree/";  // a trailing separator still names the sibling partial folder
  std::filesystem::create_directories(output);
  write_file(output / "t", "old");
  {
    PartialFolder partial(output);
    EXPECT_EQ(partial.path(),
              std::filesystem::path(dir / "tree").string() + fmt::format(".partial-{}", getpid()));
    write_file(partial.path() / "t", "half");
  }
  EXPECT_FALSE(std::filesystem::exists(partial_output_path(dir / "tree")));
  EXPECT_EQ(read_text(output / "t"), "old");
}

// The same full disk for a byte buffer: the error names the file, nothing is renamed.
TEST(BytesAtomically, AFailedFlushAtCloseNamesTheFileAndRenamesNothing) {
  testing::ScratchDir dir("atomic output");
  const auto path = dir / "value";
  std::filesystem::create_symlink("/dev/full", partial_output_path(path));
  const std::vector<std::uint8_t> bytes(100, 7);  // fits the stream's buffer: fails only when flushed
  try {
    write_bytes_atomically(path, bytes, "the .npy file");
    ADD_FAILURE() << "no error for a write to /dev/full";
  } catch (const DataError& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(std::string(error.what()).find("cannot write the .npy file"), std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(path)));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(partial_output_path(path))));
}

}  // namespace
}  // namespace gnssguard
