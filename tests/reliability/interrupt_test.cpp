// SIGINT to a stage while its output file is open: exit 130, the interrupt message, and neither
// the output nor its temporary .partial file left (the handler removes open temporaries). Runs
// under the sanitizers too (label reliability); the paper-scale interrupt test is in tests/durability.
#include <gtest/gtest.h>

#include <thread>

#include "durability/experiment_runs.hpp"

namespace gnssguard::testing {
namespace {

// A stage interrupted while its output is open (ingest writes segment by segment) must not leave
// the half-written temporary file behind either.
TEST(Interrupt, SigintWhileAStageWritesRemovesItsTemporaryFile) {
  ScratchDir dir("interrupt");
  // Many segments, each a link to the real one: ingest writes for about a second (Release), so the
  // signal, sent as soon as the temporary file appears, finds it still open.
  for (int segment = 0; segment < 400; ++segment) {
    fs::create_directories(dir / "data/route");
    fs::create_directory_symlink(real_segment_dir(), dir / "data/route" / std::to_string(segment));
  }
  const fs::path output = dir / "out/ingest.h5";
  fs::create_directories(output.parent_path());
  ToolProcess ingest("gnssguard-ingest", {"--data", (dir / "data").string(), "--out", output.string()},
                     dir / "ingest.log");
  ASSERT_TRUE(ingest.started());
  const auto start = std::chrono::steady_clock::now();
  bool writing = false;
  while (!writing && seconds_since(start) < 60.0) {
    for (const auto& entry : fs::directory_iterator(output.parent_path()))
      writing |= entry.path().string().find(".partial") != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(writing) << read_text(dir / "ingest.log");
  ingest.signal_group(SIGINT);
  EXPECT_EQ(ingest.wait(), 130) << read_text(dir / "ingest.log");
  EXPECT_NE(read_text(dir / "ingest.log").find("interrupted"), std::string::npos)
      << read_text(dir / "ingest.log");
  for (const auto& entry : fs::directory_iterator(output.parent_path()))
    ADD_FAILURE() << "left behind: " << entry.path();
}

}  // namespace
}  // namespace gnssguard::testing
