// The real-data suite (experiments/attack-suite-comma2k19.toml: thresholds set on the drive's own
// first part) end to end on a 5 Hz receiver with no receiver setting: a synthetic two-minute 5 Hz
// tree (synth gnss_rate_hz = 5) goes through every stage to detect, align measures the 0.2 s epoch,
// and detect has a result for every scenario and detector (issue 22, "the receiver as it is").
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "io/hdf5_reader.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

// The shipped suite with synth in front of its stages, one evaluation seed, no report and no
// external trace (drawn for the real segment's place), on a 5 Hz synthetic drive.
std::string five_hertz_suite_manifest() {
  std::ifstream in(fs::path(GNSSGUARD_SOURCE_DIR) / "experiments/attack-suite-comma2k19.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string manifest = text.str().substr(0, text.str().find("[[detect.trace]]"));
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = manifest.find(from);
    if (at == std::string::npos) throw std::runtime_error("the suite manifest no longer has " + from);
    manifest.replace(at, from.size(), to);
  };
  replace("stages = [\"ingest\", ", "stages = [\"synth\", \"ingest\", ");
  replace("\"detect\", \"report\"]", "\"detect\"]");
  replace("seeds = [1, 2, 3]", "seeds = [1]");
  return manifest + "\n[synth]\ngnss_rate_hz = 5\nsegments = 2\nsegments_per_route = 2\n";
}

TEST(FiveHertzSuite, TheRealDataSuiteRunsToDetectWithoutAnyReceiverSetting) {
  const testing::ScratchDir dir("five-hertz-suite");
  const std::string manifest = five_hertz_suite_manifest();
  ASSERT_EQ(manifest.find("[align]"), std::string::npos) << "the suite sets the receiver";
  std::ofstream(dir / "suite.toml") << manifest;
  const testing::CommandResult run =
      testing::run_tool("gnssguard", {"run", (dir / "suite.toml").string(), "--out", (dir / "runs").string(),
                                      "--reports", (dir / "reports").string(), "--threads", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const fs::path out = dir.path() / "runs/attack-suite-comma2k19";

  const Hdf5Reader align(out / "align.h5");
  for (const std::string& segment : align.members("/segments"))
    EXPECT_EQ(align.number_attribute("/segments/" + segment, "epoch_s"), 0.2) << segment;

  const Hdf5Reader attacks(out / "attacks.h5");
  std::set<std::string> scenarios;
  for (const std::string& id : attacks.members("/scenarios"))
    scenarios.insert(attacks.string_attribute("/scenarios/" + id, "name"));
  EXPECT_EQ(scenarios.size(), 17u);  // the suite's 16 attacks and its no-attack control

  const Hdf5Reader detect(out / "detect.h5");
  const std::vector<std::string> detectors = detect.strings_attribute("/detectors", "names");
  EXPECT_EQ(detectors.size(), 5u);
  const std::vector<std::string> scenario = detect.read_strings("/results/scenario");
  const std::vector<std::string> detector = detect.read_strings("/results/detector");
  std::map<std::pair<std::string, std::string>, int> rows;
  for (std::size_t r = 0; r < scenario.size(); ++r) ++rows[{scenario[r], detector[r]}];
  for (const std::string& s : scenarios)
    for (const std::string& d : detectors) EXPECT_EQ((rows[{s, d}]), 1) << s << " " << d;
  for (const std::string& d : detectors)
    EXPECT_GT(detect.number_attribute("/clean/" + d, "clean_hours"), 0.0) << d;
}

}  // namespace
}  // namespace gnssguard
