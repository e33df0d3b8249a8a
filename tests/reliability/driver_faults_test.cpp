// The driver's part of issue 21's fault battery: an empty stage list, names and paths that would put
// outputs in the wrong place, manifests that are not files, a run folder two runs write at once,
// signals to the driver alone, outputs and data edited behind the up-to-date check's back, and a
// synthetic tree larger than the disk. Each test pins the one-line error or the re-run it promises.
#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>

#include <cmath>
#include <thread>

#include "core/content_listing.hpp"
#include "core/provenance.hpp"
#include "durability/experiment_runs.hpp"

namespace gnssguard::testing {
namespace {

fs::path write_manifest(const fs::path& folder, const std::string& text, const std::string& name = "m.toml") {
  fs::create_directories(folder);
  const fs::path path = folder / name;
  std::ofstream(path) << text;
  return path;
}

CommandResult gnssguard(const std::vector<std::string>& arguments) {
  return run_tool("gnssguard", arguments);
}

std::size_t lines_of(const std::string& text) { return non_empty_lines(text).size(); }

// A small synthetic experiment: two short segments, ingested.
const char* const kSmallSynth =
    "[experiment]\nname = \"small\"\nstages = [\"synth\", \"ingest\"]\n"
    "[synth]\nroad = \"freeway\"\nsegments = 2\nsegments_per_route = 2\nduration_s = 20.0\n";

TEST(DriverFaults, EmptyStageListIsOneLineExit2NamingTheKey) {
  ScratchDir dir("driver-faults");
  const fs::path manifest = write_manifest(dir.path(), "[experiment]\nstages = []\n");
  for (const std::string command : {"run", "status"}) {
    const CommandResult result = gnssguard({command, manifest.string(), "--out", (dir / "runs").string()});
    EXPECT_EQ(result.exit_code, 2) << command << ": " << result.output;
    EXPECT_NE(result.output.find("experiment.stages"), std::string::npos) << result.output;
    EXPECT_NE(result.output.find(manifest.string()), std::string::npos) << result.output;
    EXPECT_EQ(lines_of(result.output), 1u) << result.output;
  }
  const fs::path sweep = write_manifest(
      dir.path(), "[experiment]\nstages = []\n[sweep.axes]\n\"train.seed\" = [1, 2]\n", "sweep.toml");
  const CommandResult result = gnssguard({"run", sweep.string(), "--out", (dir / "runs").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("experiment.stages"), std::string::npos) << result.output;
}

TEST(DriverFaults, ExperimentNameThatIsNoPlainFolderNameIsRefused) {
  ScratchDir dir("driver-faults");
  for (const std::string name : {"..", ".", "a/../.."}) {
    const fs::path manifest =
        write_manifest(dir.path(), "[experiment]\nname = \"" + name + "\"\nstages = [\"synth\"]\n");
    const CommandResult result = gnssguard({"run", manifest.string(), "--out", (dir / "runs").string()});
    EXPECT_EQ(result.exit_code, 2) << name << ": " << result.output;
    EXPECT_NE(result.output.find("experiment.name"), std::string::npos) << result.output;
  }
  EXPECT_FALSE(fs::exists(dir / "runs")) << "nothing may be written for a refused name";
}

TEST(DriverFaults, ManifestThatIsAFolderOrAPipeSaysSo) {
  ScratchDir dir("driver-faults");
  fs::create_directories(dir / "folder.toml");
  CommandResult result = gnssguard({"run", (dir / "folder.toml").string(), "--dry-run"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("is a folder"), std::string::npos) << result.output;
  ASSERT_EQ(mkfifo((dir / "pipe.toml").c_str(), 0600), 0);
  result = gnssguard({"run", (dir / "pipe.toml").string(), "--dry-run"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("not a regular file"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("no such file"), std::string::npos) << result.output;
}

TEST(DriverFaults, DryRunChecksTheStageTablesLikeARun) {
  ScratchDir dir("driver-faults");
  const fs::path manifest =
      write_manifest(dir.path(), std::string(kSmallSynth) + "[ingest]\non_bad_segment = \"shrug\"\n");
  const CommandResult result =
      gnssguard({"run", manifest.string(), "--dry-run", "--out", (dir / "runs").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("ingest.on_bad_segment"), std::string::npos) << result.output;
}

TEST(DriverFaults, StageOutputOnOrInsideItsInputIsRefused) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  ScratchDir dir("driver-faults");
  copy_real_segment(dir / "data/route/0");
  // Inside the data folder it reads: ingest.h5 would change the folder's own fingerprint.
  CommandResult result = run_tool(
      "gnssguard-ingest", {"--data", (dir / "data").string(), "--out", (dir / "data/ingest.h5").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--out"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir / "data/ingest.h5"));
  // The very file it reads.
  ASSERT_EQ(
      run_tool("gnssguard-ingest", {"--data", (dir / "data").string(), "--out", (dir / "ingest.h5").string()})
          .exit_code,
      0);
  const std::string before = content_listing(dir / "ingest.h5");
  result = run_tool("gnssguard-align",
                    {"--ingest", (dir / "ingest.h5").string(), "--out", (dir / "ingest.h5").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--ingest"), std::string::npos) << result.output;
  EXPECT_EQ(content_listing(dir / "ingest.h5"), before) << "the input was overwritten";
}

TEST(DriverFaults, RunFolderInsideTheDataRootIsRefused) {
  ScratchDir dir("driver-faults");
  fs::create_directories(dir / "data/route/0");
  const fs::path manifest = write_manifest(dir.path(), "[experiment]\nstages = [\"ingest\", \"align\"]\n");
  const CommandResult result = gnssguard({"run", manifest.string(), "--data-root", (dir / "data").string(),
                                          "--out", (dir / "data/inside").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("inside the data folder"), std::string::npos) << result.output;
  EXPECT_EQ(lines_of(result.output), 1u) << result.output;
  EXPECT_FALSE(fs::exists(dir / "data/inside")) << "refused before anything was written";
}

TEST(DriverFaults, SynthRefusesATreeLargerThanTheFreeSpace) {
  ScratchDir dir("driver-faults");
  struct statvfs filesystem {};
  ASSERT_EQ(statvfs(dir.path().c_str(), &filesystem), 0);
  const double free_bytes =
      static_cast<double>(filesystem.f_bavail) * static_cast<double>(filesystem.f_frsize);
  if (free_bytes > 100e9) GTEST_SKIP() << "the scratch filesystem has more than 100 GB free";
  const auto start = std::chrono::steady_clock::now();
  // Under `timeout`: a synth that did start would write until the disk is full.
  const CommandResult result =
      run_command("timeout", {"10", (fs::path(GNSSGUARD_BIN_DIR) / "gnssguard-synth").string(), "--segments",
                              "100000", "--out", (dir / "synth").string()});
  EXPECT_EQ(result.exit_code, 3) << result.output;
  EXPECT_NE(result.output.find("MB free"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find((dir / "synth").string()), std::string::npos) << result.output;
  EXPECT_EQ(lines_of(result.output), 1u) << result.output;
  EXPECT_LT(seconds_since(start), 10.0) << "refused before writing";
}

/// Holds the run lock of `run_dir` as another run would, with `holder` as its line.
class HeldLock {
 public:
  HeldLock(const fs::path& run_dir, const std::string& holder) {
    fs::create_directories(run_dir);
    fd_ = open((run_dir / ".gnssguard-run.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    EXPECT_EQ(flock(fd_, LOCK_EX | LOCK_NB), 0);
    EXPECT_EQ(write(fd_, holder.data(), holder.size()), static_cast<ssize_t>(holder.size()));
  }
  ~HeldLock() { release(); }
  void release() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

TEST(DriverFaults, SecondRunIntoOneFolderRefusesNamingTheHolderAndStatusStillWorks) {
  ScratchDir dir("driver-faults");
  const fs::path manifest = write_manifest(dir.path(), kSmallSynth);
  HeldLock lock(dir / "runs/small", "pid 424242, seed 7, gnssguard run other.toml\n");
  const auto start = std::chrono::steady_clock::now();
  CommandResult result = gnssguard({"run", manifest.string(), "--out", (dir / "runs").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("pid 424242, seed 7"), std::string::npos) << result.output;
  EXPECT_LT(seconds_since(start), 5.0) << "refused at once, without waiting";
  EXPECT_FALSE(fs::exists(dir / "runs/small/synth")) << result.output;
  result = gnssguard({"status", manifest.string(), "--out", (dir / "runs").string()});
  EXPECT_EQ(result.exit_code, 0) << result.output;
}

TEST(DriverFaults, WaitLockRunsOnceTheHolderIsDone) {
  ScratchDir dir("driver-faults");
  const fs::path manifest = write_manifest(dir.path(), kSmallSynth);
  auto lock = std::make_unique<HeldLock>(dir / "runs/small", "pid 1, the test\n");
  ToolProcess driver("gnssguard", {"run", manifest.string(), "--out", (dir / "runs").string(), "--wait-lock"},
                     dir / "driver.log");
  ASSERT_TRUE(driver.started());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_FALSE(fs::exists(dir / "runs/small/synth/synth.h5")) << read_text(dir / "driver.log");
  lock.reset();
  EXPECT_EQ(driver.wait(), 0) << read_text(dir / "driver.log");
  EXPECT_NE(read_text(dir / "driver.log").find("waiting for"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "runs/small/ingest.h5")) << read_text(dir / "driver.log");
}

void signal_to_the_driver_stops_its_stage(int signal_number, int expected_exit, const std::string& name) {
  ScratchDir dir("driver-faults");
  // Ingest of 400 links to the real segment writes for about a second: long enough to be caught.
  for (int segment = 0; segment < 400; ++segment) {
    fs::create_directories(dir / "data/route");
    fs::create_directory_symlink(real_segment_dir(), dir / "data/route" / std::to_string(segment));
  }
  const fs::path manifest =
      write_manifest(dir.path(), "[experiment]\nname = \"sig\"\nstages = [\"ingest\"]\n");
  const fs::path log = dir / "driver.log";
  ToolProcess driver(
      "gnssguard",
      {"run", manifest.string(), "--data-root", (dir / "data").string(), "--out", (dir / "runs").string()},
      log);
  ASSERT_TRUE(driver.started());
  const auto start = std::chrono::steady_clock::now();
  bool writing = false;
  while (!writing && seconds_since(start) < 60.0) {
    std::error_code error;
    for (auto it = fs::directory_iterator(dir / "runs/sig", error); !error && it != fs::directory_iterator();
         it.increment(error))
      writing |= it->path().string().find(".partial") != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(writing) << read_text(log);
  driver.signal_process(signal_number);  // the driver alone, not its stage
  EXPECT_EQ(driver.wait(), expected_exit) << read_text(log);
  const std::string output = read_text(log);
  EXPECT_NE(output.find("interrupted by " + name), std::string::npos) << output;
  EXPECT_NE(output.find("ingest"), std::string::npos) << output;
  // Had the stage outlived the driver, it would commit ingest.h5 within a couple of seconds.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  EXPECT_FALSE(fs::exists(dir / "runs/sig/ingest.h5")) << "the stage committed after the driver ended";
  for (const auto& entry : fs::directory_iterator(dir / "runs/sig"))
    EXPECT_EQ(entry.path().filename(), ".gnssguard-run.lock") << "left behind: " << entry.path();
}

TEST(DriverFaults, SigtermToTheDriverAloneStopsItsStageAndExits143) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  signal_to_the_driver_stops_its_stage(SIGTERM, 143, "SIGTERM");
}

TEST(DriverFaults, SigintToTheDriverAloneStopsItsStageAndExits130) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  signal_to_the_driver_stops_its_stage(SIGINT, 130, "SIGINT");
}

TEST(DriverFaults, FolderFingerprintSeesASameSizeEditWithItsMtimeRestored) {
  ScratchDir dir("driver-faults");
  fs::create_directories(dir / "data/route/0");
  std::ofstream(dir / "data/route/0/value") << "0123456789";
  const std::string before = fingerprint_input(dir / "data");
  const fs::file_time_type written = fs::last_write_time(dir / "data/route/0/value");
  std::ofstream(dir / "data/route/0/value") << "0123456780";
  fs::last_write_time(dir / "data/route/0/value", written);
  EXPECT_NE(fingerprint_input(dir / "data"), before);
}

/// Runs `manifest` into dir/runs and dir/reports; returns the driver's output.
std::string run_into(const ScratchDir& dir, const fs::path& manifest) {
  const CommandResult result = gnssguard(
      {"run", manifest.string(), "--out", (dir / "runs").string(), "--reports", (dir / "reports").string()});
  EXPECT_EQ(result.exit_code, 0) << result.output;
  return result.output;
}

bool reran(const std::string& output, const std::string& stage) {
  return output.find("] " + stage + ": running") != std::string::npos;
}

TEST(DriverFaults, SynthTreeEditedOrThinnedIsRemade) {
  ScratchDir dir("driver-faults");
  const fs::path manifest = write_manifest(dir.path(), kSmallSynth);
  run_into(dir, manifest);
  std::string output = run_into(dir, manifest);
  EXPECT_FALSE(reran(output, "synth") || reran(output, "ingest")) << output;

  // One byte of one array changed, size and mtime as they were.
  fs::path array;
  for (const auto& entry : fs::recursive_directory_iterator(dir / "runs/small/synth"))
    if (entry.is_regular_file() && entry.path().filename() == "value") array = entry.path();
  ASSERT_FALSE(array.empty());
  const fs::file_time_type written = fs::last_write_time(array);
  {
    std::fstream file(array, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(-1, std::ios::end);
    file.put('\x7f');
  }
  fs::last_write_time(array, written);
  output = run_into(dir, manifest);
  EXPECT_TRUE(reran(output, "synth")) << output;

  fs::remove(array);  // a file deleted from the tree
  output = run_into(dir, manifest);
  EXPECT_TRUE(reran(output, "synth")) << output;
  EXPECT_TRUE(fs::exists(array));
}

TEST(DriverFaults, NanWrittenIntoTheModelRedoesTrainAndFilesDeletedFromTheReportRedoReport) {
  ScratchDir dir("driver-faults");
  const fs::path manifest = write_manifest(
      dir.path(), std::string("[experiment]\nname = \"small\"\n"
                              "stages = [\"synth\", \"ingest\", \"align\", \"label\", \"train\", "
                              "\"evaluate\", \"report\"]\n"
                              "[synth]\nroad = \"freeway\"\nsegments = 4\nsegments_per_route = 4\n"
                              "[label]\nsplit = \"counts\"\ntrain_count = 1000\nvalidation_count = 300\n"
                              "[train]\nepochs = 2\n[evaluate]\nseeds = []\n"));
  run_into(dir, manifest);
  {
    H5::H5File model((dir / "runs/small/model.h5").string(), H5F_ACC_RDWR);
    H5::DataSet parameters = model.openDataSet("model/parameters");
    std::vector<double> values(static_cast<std::size_t>(parameters.getSpace().getSimpleExtentNpoints()));
    parameters.read(values.data(), H5::PredType::NATIVE_DOUBLE);
    values[0] = std::nan("");
    parameters.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  }
  std::string output = run_into(dir, manifest);
  EXPECT_TRUE(reran(output, "train")) << output;
  EXPECT_FALSE(reran(output, "label")) << output;

  fs::path figure;
  for (const auto& entry : fs::directory_iterator(dir / "reports/small"))
    if (entry.path().extension() == ".svg") figure = entry.path();
  ASSERT_FALSE(figure.empty());
  fs::remove(figure);
  output = run_into(dir, manifest);
  EXPECT_TRUE(reran(output, "report")) << output;
  EXPECT_FALSE(reran(output, "evaluate")) << output;
  EXPECT_TRUE(fs::exists(figure));
}

}  // namespace
}  // namespace gnssguard::testing
