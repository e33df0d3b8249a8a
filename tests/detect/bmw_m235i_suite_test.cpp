// experiments/bmw-m235i.toml end to end, as the manifest stands, on the BMW M235i drive: every stage
// runs, every split of the 5.7 minutes is non-empty, detect.h5 holds one row per detector and
// scenario, and the clean test hours and false-alarm rates it reports are finite. What the rates are
// is measured, not pinned (docs/detection.md). The drive is not in the repository: the suite skips,
// naming the folder it misses, without it (testing::bmw_data_root()).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "io/hdf5_reader.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

const std::vector<std::string> kDetectors = {"paper", "calibrated", "displacement", "heading", "monitor"};

class BmwM235iSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path tree = testing::bmw_data_root() / "comma2k19";
    if (!fs::is_directory(tree)) {
      missing_ = "needs the BMW M235i drive's comma2k19 tree (set GNSSGUARD_BMW_DATA); not present at " +
                 tree.string();
      return;
    }
    dir_ = new testing::ScratchDir("bmw-m235i");
    // The manifest's data_root is relative to the repository's top folder, not to where ctest runs.
    const fs::path manifest = fs::path(GNSSGUARD_SOURCE_DIR) / "experiments/bmw-m235i.toml";
    run_ = testing::run_tool("gnssguard", {"run", manifest.string(), "--data-root", tree.string(), "--out",
                                           (dir_->path() / "runs").string(), "--reports",
                                           (dir_->path() / "reports").string(), "--threads", "2"});
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!missing_.empty()) GTEST_SKIP() << missing_;
    ASSERT_EQ(run_.exit_code, 0) << run_.output;
  }
  static fs::path run_file(const char* name) { return dir_->path() / "runs/bmw-m235i" / name; }

  static testing::ScratchDir* dir_;
  static std::string missing_;
  static testing::CommandResult run_;
};
testing::ScratchDir* BmwM235iSuite::dir_ = nullptr;
std::string BmwM235iSuite::missing_;
testing::CommandResult BmwM235iSuite::run_;

TEST_F(BmwM235iSuite, EveryStageRunsOnTheDriveAndTheReportIsWritten) {
  for (const char* file :
       {"ingest.h5", "align.h5", "label.h5", "model.h5", "evaluate.h5", "attacks.h5", "detect.h5"}) {
    EXPECT_TRUE(fs::exists(run_file(file))) << file;
  }
  EXPECT_TRUE(fs::exists(dir_->path() / "reports/bmw-m235i/index.html"));
}

TEST_F(BmwM235iSuite, TrainValidationAndTestSplitsAreEachNonEmpty) {
  const std::vector<std::int64_t> split = Hdf5Reader(run_file("label.h5")).read_int64("/samples/split");
  std::map<std::int64_t, std::size_t> count;
  for (std::int64_t s : split) ++count[s];
  for (std::int64_t s : {0, 1, 2})
    EXPECT_GT(count[s], 0u) << "split " << s << " (0 train, 1 validation, 2 test)";
}

TEST_F(BmwM235iSuite, DetectHoldsOneRowPerDetectorAndScenarioWithTheControlAmongThem) {
  const Hdf5Reader attacks(run_file("attacks.h5"));
  std::set<std::string> scenarios;
  for (const std::string& id : attacks.members("/scenarios"))
    scenarios.insert(attacks.string_attribute("/scenarios/" + id, "name"));
  EXPECT_EQ(scenarios.size(), 17u);  // the comma suite's 16 attacks and its no-attack control
  EXPECT_TRUE(scenarios.count("no_attack_control"));

  const Hdf5Reader detect(run_file("detect.h5"));
  EXPECT_EQ(detect.strings_attribute("/detectors", "names"), kDetectors);
  const std::vector<std::string> scenario = detect.read_strings("/results/scenario");
  const std::vector<std::string> detector = detect.read_strings("/results/detector");
  const Eigen::MatrixXd table = detect.read_matrix("/results/table", 5);
  ASSERT_EQ(scenario.size(), detector.size());
  ASSERT_EQ(static_cast<std::size_t>(table.rows()), scenario.size());
  std::map<std::pair<std::string, std::string>, int> rows;
  for (std::size_t r = 0; r < scenario.size(); ++r) {
    ++rows[{scenario[r], detector[r]}];
    EXPECT_TRUE(table(r, 0) == 0.0 || table(r, 0) == 1.0) << scenario[r] << " " << detector[r];
  }
  EXPECT_EQ(rows.size(), scenarios.size() * kDetectors.size());
  for (const std::string& s : scenarios)
    for (const std::string& d : kDetectors) EXPECT_EQ((rows[{s, d}]), 1) << s << " " << d;
}

TEST_F(BmwM235iSuite, CleanTestHoursAndFalseAlarmRatesAreFinite) {
  const Hdf5Reader detect(run_file("detect.h5"));
  for (const std::string& d : kDetectors) {
    const std::string clean = "/clean/" + d;
    const double hours = detect.number_attribute(clean, "clean_hours");
    const double rate = detect.number_attribute(clean, "false_alarms_per_hour");
    const double upper = detect.number_attribute(clean, "false_alarms_per_hour_upper95");
    const std::int64_t events = detect.integer_attribute(clean, "alarm_events");
    // The test split is the last fifth of 342 s: about 68 s, whatever the detectors do on it.
    EXPECT_GT(hours, 60.0 / 3600) << d;
    EXPECT_LT(hours, 80.0 / 3600) << d;
    EXPECT_TRUE(std::isfinite(rate)) << d;
    EXPECT_TRUE(std::isfinite(upper)) << d;
    EXPECT_GE(events, 0) << d;
    EXPECT_NEAR(rate, static_cast<double>(events) / hours, 1e-9 * (1 + rate)) << d;
    EXPECT_GT(upper, rate) << d;
    EXPECT_TRUE(std::isfinite(detect.number_attribute("/detectors/" + d, "threshold"))) << d;
  }
}

}  // namespace
}  // namespace gnssguard
