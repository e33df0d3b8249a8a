// gnssguard-detect end to end on the real segment: an external route equal to an injected
// scenario's spoofed track is scored exactly like that scenario, attacks.h5 round-trips through
// --trace, the equal-false-alarm comparison is written, and bad traces are one-line errors naming
// the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io/hdf5_reader.hpp"
#include "io/kml_route.hpp"
#include "io/route_file.hpp"
#include "report/report_data.hpp"
#include "report/report_tables.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

constexpr const char* kManifest = R"(
[experiment]
name = "trace"
seed = 1
stages = ["ingest", "align", "label", "train", "evaluate", "attack-inject", "detect"]

[ingest]
on_bad_segment = "skip"

[label]
split = "fractions"
train_fraction = 0.6
validation_fraction = 0.2

[train]
epochs = 15

[evaluate]
seeds = [1]

[[attack-inject.scenario]]
name = "rotate"
type = "rotate"
rate_degps = 10.0
onset_s = 20.0

[[attack-inject.scenario]]
name = "drift"
type = "drift"
rate_mps = 1.0
onset_s = 25.0

[detect]
equal_false_alarm_per_hour = [0.0, 700.0]
)";

/// One (scenario, detector) row of a detect.h5 table: every column, NaN compared as equal.
std::vector<double> table_row(const Hdf5Reader& detect, const std::string& group, const std::string& scenario,
                              const std::string& detector, double target = NAN) {
  const auto scenarios = detect.read_strings(group + "/scenario");
  const auto detectors = detect.read_strings(group + "/detector");
  const Eigen::MatrixXd table = detect.read_matrix(group + "/table");
  for (std::size_t r = 0; r < scenarios.size(); ++r) {
    const auto row = static_cast<Eigen::Index>(r);
    if (scenarios[r] != scenario || detectors[r] != detector ||
        (!std::isnan(target) && table(row, 0) != target))
      continue;
    std::vector<double> values;
    for (Eigen::Index c = 0; c < table.cols(); ++c)
      values.push_back(std::isnan(table(row, c)) ? -12345.0 : table(row, c));
    return values;
  }
  return {};
}

class DetectStage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
    dir_ = new testing::ScratchDir("detect-stage");
    std::ofstream(dir_->path() / "trace.toml") << kManifest;
    pipeline_ = testing::run_tool(
        "gnssguard", {"run", (dir_->path() / "trace.toml").string(), "--data-root",
                      testing::real_data_root().string(), "--out", (dir_->path() / "runs").string()});
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path run_file(const std::string& name) { return dir_->path() / "runs/trace" / name; }
  /// gnssguard detect on the run's inputs (attacks.h5 only when `with_attacks`) plus `extra`.
  static testing::CommandResult detect(bool with_attacks, const fs::path& out,
                                       const std::vector<std::string>& extra, const fs::path& manifest = {}) {
    std::vector<std::string> arguments = {
        "detect", "--manifest", (manifest.empty() ? dir_->path() / "trace.toml" : manifest).string()};
    for (const std::string role : {"model", "evaluate", "attacks", "align", "label"}) {
      if (!with_attacks && role == "attacks") continue;
      arguments.insert(arguments.end(), {"--" + role, run_file(role + ".h5").string()});
    }
    arguments.insert(arguments.end(), {"--out", out.string()});
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return testing::run_tool("gnssguard", arguments);
  }
  static std::vector<std::string> detector_names() {
    return Hdf5Reader(run_file("detect.h5")).strings_attribute("/detectors", "names");
  }

  static testing::ScratchDir* dir_;
  static testing::CommandResult pipeline_;
};
testing::ScratchDir* DetectStage::dir_ = nullptr;
testing::CommandResult DetectStage::pipeline_;

TEST_F(DetectStage, RouteFileEqualToAnInjectedTrackGivesThatScenariosDetections) {
  ASSERT_EQ(pipeline_.exit_code, 0) << pipeline_.output;
  const Hdf5Reader attacks(run_file("attacks.h5"));
  const Eigen::VectorXd lat = attacks.read_vector("/scenarios/0/spoofed_lat_deg");
  const Eigen::VectorXd lon = attacks.read_vector("/scenarios/0/spoofed_lon_deg");
  const std::int64_t onset_fix = attacks.integer_attribute("/scenarios/0", "onset_fix");
  std::vector<LatLonDeg> route;
  for (Eigen::Index i = onset_fix; i < lat.size(); ++i) route.push_back({lat[i], lon[i]});
  write_kml_route(dir_->path() / "rotate.kml", route);

  const fs::path out = dir_->path() / "with-trace.h5";
  const testing::CommandResult run =
      detect(true, out,
             {"--trace", (dir_->path() / "rotate.kml").string(), "--segment",
              std::to_string(attacks.integer_attribute("/scenarios/0", "segment")), "--onset-s", "20"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Hdf5Reader detect_file(out);
  for (const std::string& detector : detector_names()) {
    const std::vector<double> injected = table_row(detect_file, "/results", "rotate", detector);
    ASSERT_FALSE(injected.empty()) << detector;
    EXPECT_EQ(table_row(detect_file, "/results", "trace:rotate", detector), injected) << detector;
    for (double target : {0.0, 700.0}) {
      const std::vector<double> at_rate = table_row(detect_file, "/equal_far", "rotate", detector, target);
      ASSERT_FALSE(at_rate.empty()) << detector << " " << target;
      EXPECT_EQ(table_row(detect_file, "/equal_far", "trace:rotate", detector, target), at_rate)
          << detector << " " << target;
    }
  }
  EXPECT_EQ(detect_file.integer_attribute("/scenarios/trace_0", "external"), 1);
  EXPECT_EQ(detect_file.integer_attribute("/scenarios/trace_0", "onset_fix"), onset_fix);
  EXPECT_EQ(detect_file.read_vector("/scenarios/trace_0/spoofed_lat_deg"), lat);
}

TEST_F(DetectStage, AttacksFileWrittenByAttackInjectRoundTripsThroughTrace) {
  ASSERT_EQ(pipeline_.exit_code, 0) << pipeline_.output;
  const fs::path out = dir_->path() / "only-trace.h5";
  const testing::CommandResult run = detect(false, out, {"--trace", run_file("attacks.h5").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Hdf5Reader original(run_file("detect.h5")), traced(out);
  for (const std::string& detector : detector_names()) {
    EXPECT_EQ(traced.number_attribute("/detectors/" + detector, "threshold"),
              original.number_attribute("/detectors/" + detector, "threshold"));
    for (const char* scenario : {"rotate", "drift"}) {
      const std::vector<double> expected = table_row(original, "/results", scenario, detector);
      ASSERT_FALSE(expected.empty()) << scenario << " " << detector;
      EXPECT_EQ(table_row(traced, "/results", std::string("trace:attacks/") + scenario, detector), expected)
          << scenario << " " << detector;
    }
  }
}

TEST_F(DetectStage, EqualFalseAlarmThresholdsHoldTheirBudgetOnTheCleanTestDrives) {
  ASSERT_EQ(pipeline_.exit_code, 0) << pipeline_.output;
  const Hdf5Reader detect_file(run_file("detect.h5"));
  const double clean_hours = detect_file.number_attribute("/equal_far", "clean_hours");
  EXPECT_NEAR(detect_file.number_attribute("/equal_far", "resolution_per_hour"), 1.0 / clean_hours, 1e-9);
  const Eigen::MatrixXd summary = detect_file.read_matrix("/equal_far/summary", 8);
  const auto names = detect_file.read_strings("/equal_far/summary_detector");
  ASSERT_EQ(names.size(), detector_names().size() * 2);
  for (Eigen::Index r = 0; r < summary.rows(); ++r) {
    EXPECT_LE(summary(r, 2), summary(r, 0) + 1e-9)
        << names[static_cast<std::size_t>(r)];  // achieved <= target
    EXPECT_NEAR(summary(r, 2), summary(r, 3) / clean_hours, 1e-9);
    if (summary(r, 0) == 0.0) {
      EXPECT_EQ(summary(r, 3), 0.0);
    }
  }
  // The paper detector and the calibrated ones share one score, so at equal rates they agree.
  const Eigen::MatrixXd table = detect_file.read_matrix("/equal_far/table", 7);
  EXPECT_EQ(table_row(detect_file, "/equal_far", "drift", "paper", 0.0)[2],
            table_row(detect_file, "/equal_far", "drift", "calibrated_max", 0.0)[2]);
}

TEST_F(DetectStage, BadTracesAreOneLineErrorsNamingTheFileAndTheProblem) {
  ASSERT_EQ(pipeline_.exit_code, 0) << pipeline_.output;
  const fs::path out = dir_->path() / "bad.h5";
  auto expect_error = [&](const std::vector<std::string>& extra, int exit_code,
                          const std::vector<std::string>& needles) {
    const testing::CommandResult run = detect(false, out, extra);
    EXPECT_EQ(run.exit_code, exit_code) << run.output;
    EXPECT_EQ(testing::non_empty_lines(run.output).size(), 1u) << run.output;
    for (const std::string& needle : needles)
      EXPECT_NE(run.output.find(needle), std::string::npos) << needle << " in " << run.output;
    EXPECT_FALSE(fs::exists(out));
  };
  // Not the attacks.h5 layout.
  expect_error({"--trace", run_file("align.h5").string()}, 3,
               {run_file("align.h5").string(), "attacks.h5 layout"});
  // A route longer than the segment after the onset.
  std::vector<LatLonDeg> long_route;
  for (int k = 0; k < 5000; ++k) long_route.push_back({37.4 + 1e-6 * k, -122.1});
  write_kml_route(dir_->path() / "long.kml", long_route);
  expect_error({"--trace", (dir_->path() / "long.kml").string(), "--segment", "0", "--onset-s", "10"}, 3,
               {"long.kml", "5000 vertices"});
  // Out-of-range coordinates.
  std::ofstream(dir_->path() / "range.csv") << "lat,lon\n37.4,-122.1\n37.4,-190.0\n";
  expect_error({"--trace", (dir_->path() / "range.csv").string(), "--segment", "0", "--onset-s", "10"}, 3,
               {"range.csv"});
  // A route needs its segment; trace settings need a trace.
  expect_error({"--trace", (dir_->path() / "long.kml").string()}, 2, {"long.kml", "segment"});
  expect_error({"--segment", "0"}, 2, {"--trace"});
}

// The shipped example trace for the real drive, given in the manifest instead of on the command line.
TEST_F(DetectStage, ManifestTraceTablesAreScoredAndShownInTheReportTables) {
  ASSERT_EQ(pipeline_.exit_code, 0) << pipeline_.output;
  const fs::path gpx = fs::path(GNSSGUARD_SOURCE_DIR) / "data/routes/comma2k19-example-exit-spoof.gpx";
  const fs::path manifest = dir_->path() / "with-trace.toml";
  std::ofstream(manifest) << kManifest << "\n[[detect.trace]]\nfile = \"" << gpx.string()
                          << "\"\nsegment = 0\nname = \"fake_exit\"\n";
  const fs::path out = dir_->path() / "manifest-trace.h5";
  const testing::CommandResult run = detect(true, out, {}, manifest);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const report::DetectData data = report::read_detect_data(out);
  ASSERT_EQ(data.external_scenarios.size(), 1u);
  EXPECT_EQ(data.external_scenarios[0].name, "fake_exit");
  EXPECT_EQ(data.external_scenarios[0].source, gpx.string());
  const auto external = report::external_trace_table(data);
  ASSERT_TRUE(external);
  ASSERT_EQ(external->rows.size(), 1u);
  EXPECT_EQ(external->rows[0].size(), external->header.size());
  EXPECT_EQ(external->rows[0][0], "fake_exit");
  // Sideways at 0.3 m/s^2: 0.15 m after 1 s, a step of that size in the wrong direction; the
  // displacement detector must see it within a few seconds.
  const std::vector<double> displacement =
      table_row(Hdf5Reader(out), "/results", "fake_exit", "displacement");
  ASSERT_FALSE(displacement.empty());
  EXPECT_EQ(displacement[0], 1.0);
  EXPECT_LT(displacement[1], 3.0);
  const auto equal = report::equal_false_alarm_table(data);
  ASSERT_TRUE(equal);
  EXPECT_EQ(equal->rows.size(), data.detectors.size() * 2);
  EXPECT_FALSE(
      report::external_trace_table(report::read_detect_data(run_file("detect.h5"))));  // no trace, no table

  std::ofstream(dir_->path() / "typo.toml")
      << kManifest << "\n[[detect.trace]]\nfile = \"" << gpx.string() << "\"\nsegment = 0\nonset = 3\n";
  const testing::CommandResult typo = detect(true, out, {}, dir_->path() / "typo.toml");
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_NE(typo.output.find("onset"), std::string::npos) << typo.output;
}

}  // namespace
}  // namespace gnssguard
