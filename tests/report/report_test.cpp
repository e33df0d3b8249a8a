// End-to-end tests of the report stage on a small fixture experiment: the folder, its figures, the
// paper-versus-ours numbers read from HDF5, missing inputs, and the page in headless Chromium.
#include "report/report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <pugixml.hpp>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "experiment/driver.hpp"
#include "io/hdf5_reader.hpp"
#include "io/provenance_attributes.hpp"
#include "report/report_tables.hpp"
#include "report_fixture.hpp"
#include "support/test_support.hpp"

namespace gnssguard::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Provenance report_provenance() { return make_provenance("report", "", 7, {}); }

/// The Markdown table row whose first cell is `quantity`.
std::string markdown_row(const std::string& markdown, const std::string& quantity) {
  const std::size_t start = markdown.find("| " + quantity + " |");
  if (start == std::string::npos) return {};
  return markdown.substr(start, markdown.find('\n', start) - start);
}

class ReportStage : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = testing::fresh_folder(::testing::UnitTest::GetInstance()->current_test_info()->name());
    output_ = folder_ / "reports" / "small";
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::filesystem::path folder_;
  std::filesystem::path output_;
};

TEST_F(ReportStage, WritesTheWholeFolderForASmallExperiment) {
  const auto inputs = testing::write_experiment(folder_);
  const ReportSummary summary = run_report(inputs, output_, ReportOptions{}, report_provenance());
  EXPECT_TRUE(summary.missing_inputs.empty());
  // Figures 3, 4, search, 5, 8, ROC, scores by speed, and per scenario 9a, 9b, track.
  EXPECT_EQ(summary.figures, 7u + 2u * 3u);
  for (const char* file : {"index.html", "report.md", "report.h5"})
    EXPECT_TRUE(std::filesystem::exists(output_ / file)) << file;
  for (const auto& entry : std::filesystem::directory_iterator(output_)) {
    if (entry.path().extension() != ".svg") continue;
    const auto stem = entry.path().parent_path() / entry.path().stem();
    for (const char* extension : {".png", ".dat", ".gp"}) {
      EXPECT_TRUE(std::filesystem::exists(stem.string() + extension)) << stem << extension;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(output_.string() + fmt::format(".partial-{}", getpid())));
  EXPECT_EQ(read_provenance(output_ / "report.h5").stage, "report");
  const Hdf5Reader reader(output_ / "report.h5");
  EXPECT_EQ(reader.integer_attribute("/summary", "figures"), 13);
}

// A report killed half-way leaves its partial folder; the next report of the same target removes it
// (its process is gone) and keeps a live writer's.
TEST_F(ReportStage, RemovesThePartialFoldersOfKilledReportsAndKeepsALiveOnes) {
  const auto abandoned = output_.string() + ".partial-1073741824";  // above Linux's pid_max
  const gnssguard::testing::LivePartialWriter live(output_, true);  // holds its folder open as a writer
  for (const auto& folder : {abandoned, live.partial().string()}) {
    std::filesystem::create_directories(folder);
    std::ofstream(folder + "/figure.svg") << "half a figure";
  }
  run_report(testing::write_experiment(folder_), output_, ReportOptions{}, report_provenance());
  EXPECT_FALSE(std::filesystem::exists(abandoned));
  EXPECT_TRUE(std::filesystem::exists(live.partial()));
}

TEST_F(ReportStage, EverySvgIsWellFormedAndHoldsItsSeries) {
  run_report(testing::write_experiment(folder_), output_, ReportOptions{}, report_provenance());
  std::size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(output_)) {
    if (entry.path().extension() != ".svg") continue;
    pugi::xml_document svg;
    const pugi::xml_parse_result parsed = svg.load_file(entry.path().c_str());
    ASSERT_TRUE(parsed) << entry.path() << ": " << parsed.description();
    const std::string data = read_text(entry.path().parent_path() / (entry.path().stem().string() + ".dat"));
    const std::regex block_header("\n# index [0-9]+: ");
    const auto blocks =
        std::distance(std::sregex_iterator(data.begin(), data.end(), block_header), std::sregex_iterator());
    std::size_t groups = 0;
    for (const auto& node : svg.select_nodes("//g[starts-with(@id, 'gnuplot_plot_')]")) {
      const std::string number = std::string(node.node().attribute("id").value()).substr(13);
      if (number.find_first_not_of("0123456789") != std::string::npos) continue;
      ++groups;
      EXPECT_TRUE(node.node().select_node(".//path") || node.node().select_node(".//use"))
          << entry.path() << " group " << number;
    }
    EXPECT_EQ(groups, static_cast<std::size_t>(blocks)) << entry.path();
    ++checked;
  }
  EXPECT_EQ(checked, 13u);
  // Figure 3 plots one point per label sample (119 over the three splits), plus one key sample per split.
  pugi::xml_document fig3;
  ASSERT_TRUE(fig3.load_file((output_ / "fig3_step_distance.svg").c_str()));
  std::size_t points = 0;
  for (int group = 1; group <= 3; ++group) {
    points += fig3.select_nodes(fmt::format("//g[@id='gnuplot_plot_{}']//use", group).c_str()).size();
  }
  EXPECT_EQ(points, 119u + 3u);
  // Names with underscores are drawn literally (no gnuplot enhanced-text subscripts).
  EXPECT_THAT(read_text(output_ / "fig9b_residual_0.svg"),
              HasSubstr("Scenario exit_ramp: paper detector score"));
}

TEST_F(ReportStage, PaperVersusOursTableFollowsTheHdf5Inputs) {
  testing::FixtureValues values;
  run_report(testing::write_experiment(folder_, values), output_, ReportOptions{}, report_provenance());
  const std::string before = read_text(output_ / "report.md");
  EXPECT_THAT(markdown_row(before, "RMSE (m)"), HasSubstr("| 0.0242 | 0.0311 | +0.0069 |"));
  EXPECT_THAT(markdown_row(before, "MAE (m)"), HasSubstr("| 0.0203 | 0.0222 | +0.0019 |"));
  EXPECT_THAT(markdown_row(before, "max absolute error (m)"), HasSubstr("| 0.065 | 0.0844 | +0.0194 |"));
  EXPECT_THAT(markdown_row(before, "min absolute error (m)"), HasSubstr("| 4.6e-05 | 7.1e-05 | +2.5e-05 |"));
  EXPECT_THAT(markdown_row(before, "gamma, detection threshold (m)"),
              HasSubstr("| 1.565 | 1.584 | +0.0194 |"));
  EXPECT_THAT(markdown_row(before, "exit-ramp attack: time to detect (s)"),
              HasSubstr("| at onset (0) | 0.2 | +0.2 |"));
  EXPECT_THAT(markdown_row(before, "latency per detection step (ms)"), HasSubstr("| 5 | 0.123 | -4.877 |"));

  values.lstm_rmse_m = 0.0777;
  values.lstm_mae_m = 0.0555;
  values.lstm_max_m = 0.3;
  values.lstm_min_m = 0.001;
  values.paper_threshold_m = 1.8;
  values.exit_time_to_detect_s = 0.7;
  values.paper_step_us_median = 2500.0;
  run_report(testing::write_experiment(folder_, values), output_, ReportOptions{}, report_provenance());
  const std::string after = read_text(output_ / "report.md");
  EXPECT_THAT(markdown_row(after, "RMSE (m)"), HasSubstr("| 0.0242 | 0.0777 | +0.0535 |"));
  EXPECT_THAT(markdown_row(after, "MAE (m)"), HasSubstr("| 0.0555 |"));
  EXPECT_THAT(markdown_row(after, "max absolute error (m)"), HasSubstr("| 0.3 |"));
  EXPECT_THAT(markdown_row(after, "min absolute error (m)"), HasSubstr("| 0.001 |"));
  EXPECT_THAT(markdown_row(after, "gamma, detection threshold (m)"), HasSubstr("| 1.8 |"));
  EXPECT_THAT(markdown_row(after, "exit-ramp attack: time to detect (s)"), HasSubstr("| 0.7 |"));
  EXPECT_THAT(markdown_row(after, "latency per detection step (ms)"), HasSubstr("| 2.5 |"));
  EXPECT_THAT(read_text(output_ / "index.html"), HasSubstr("<td class=\"number\">0.0777</td>"));
}

TEST_F(ReportStage, DataSourceComesFromAlignSegmentSources) {
  testing::FixtureValues values;
  run_report(testing::write_experiment(folder_, values), output_, ReportOptions{}, report_provenance());
  EXPECT_THAT(read_text(output_ / "report.md"), HasSubstr("Data: ours real comma2k19 (1 segments)"));
  EXPECT_THAT(read_text(output_ / "report.md"), Not(HasSubstr("Not like for like")));

  const auto synth_tree = folder_ / "runs" / "synth";
  std::filesystem::create_directories(synth_tree / "Chunk_1" / "route" / "0");
  std::ofstream(synth_tree / "synth.h5") << "marker";
  values.segment_source = (synth_tree / "Chunk_1" / "route" / "0").string();
  run_report(testing::write_experiment(folder_, values), output_, ReportOptions{}, report_provenance());
  EXPECT_THAT(read_text(output_ / "report.md"),
              HasSubstr("Data: ours synthetic (gnssguard synth, 1 segments)"));
  EXPECT_THAT(read_text(output_ / "report.md"), HasSubstr("Not like for like"));
}

TEST_F(ReportStage, MissingOptionalInputsAreNotedInsteadOfFailing) {
  testing::FixtureValues values;
  testing::write_align(folder_ / "align.h5", values);
  testing::write_label(folder_ / "label.h5", values);
  // model.h5 is named but does not exist; evaluate/attacks/detect are not given at all.
  const ReportSummary summary = run_report(testing::report_inputs({{"label", folder_ / "label.h5"},
                                                                   {"model", folder_ / "model.h5"},
                                                                   {"align", folder_ / "align.h5"}}),
                                           output_, ReportOptions{}, report_provenance());
  EXPECT_EQ(summary.figures, 1u);  // Figure 3 only
  EXPECT_THAT(summary.missing_inputs, ::testing::ElementsAre("train", "evaluate", "attack-inject", "detect"));
  const std::string markdown = read_text(output_ / "report.md");
  EXPECT_THAT(markdown,
              HasSubstr("> **Missing:** model.h5 (train stage) not found at " +
                        (folder_ / "model.h5").string() + ": the loss curves and the search trace need it."));
  EXPECT_THAT(
      markdown,
      HasSubstr(
          "> **Missing:** evaluate.h5 (evaluate stage) was not given (--in): the error metrics need it."));
  EXPECT_THAT(markdown, HasSubstr("detect.h5 (detect stage) was not given (--in)"));
  EXPECT_THAT(markdown_row(markdown, "RMSE (m)"), HasSubstr("| 0.0242 | — | — |"));
  EXPECT_THAT(read_text(output_ / "index.html"), HasSubstr("<p class=\"missing\"><b>Missing:</b> model.h5"));
}

TEST_F(ReportStage, InputsAreTakenByTheirRoleWhateverTheirFileName) {
  auto inputs = testing::write_experiment(folder_);
  std::filesystem::rename(inputs[3].path, folder_ / "renamed-evaluation.h5");
  inputs[3].path = folder_ / "renamed-evaluation.h5";
  const std::vector<InputFile> files = locate_inputs(inputs);
  ASSERT_EQ(files.size(), 6u);
  EXPECT_EQ(files[3].role, "evaluate");
  EXPECT_EQ(files[3].stage, "evaluate");
  EXPECT_EQ(files[3].path, folder_ / "renamed-evaluation.h5");
  for (const InputFile& file : files) EXPECT_TRUE(file.present) << file.role;
}

TEST_F(ReportStage, AFileOfAnotherStageIsADataErrorNamingTheFileAndBothStages) {
  const auto inputs = testing::write_experiment(folder_);
  try {
    locate_inputs(testing::report_inputs({{"model", inputs[5].path}}));
    FAIL() << "expected DataError";
  } catch (const DataError& error) {
    EXPECT_THAT(error.what(), HasSubstr(inputs[5].path.string()));
    EXPECT_THAT(error.what(),
                HasSubstr("written by stage 'detect', but given as --model (the output of train)"));
  }
}

TEST_F(ReportStage, AReRunReplacesTheOldFolderWhole) {
  run_report(testing::write_experiment(folder_), output_, ReportOptions{}, report_provenance());
  std::ofstream(output_ / "stale.txt") << "from an older run";
  ReportOptions options;
  options.png = false;
  run_report(testing::write_experiment(folder_), output_, options, report_provenance());
  EXPECT_FALSE(std::filesystem::exists(output_ / "stale.txt"));
  EXPECT_FALSE(std::filesystem::exists(output_ / "fig4_loss.png"));
  EXPECT_TRUE(std::filesystem::exists(output_ / "fig4_loss.svg"));
  for (const auto& entry : std::filesystem::directory_iterator(output_.parent_path())) {
    EXPECT_EQ(entry.path().filename(), "small") << "left behind: " << entry.path();
  }
}

TEST_F(ReportStage, MissingGnuplotFailsBeforeWritingAnything) {
  ReportOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  EXPECT_THROW(run_report(testing::write_experiment(folder_), output_, options, report_provenance()),
               ConfigError);
  EXPECT_FALSE(std::filesystem::exists(output_));
}

TEST_F(ReportStage, UnknownManifestKeyIsAConfigError) {
  const Manifest manifest = Manifest::parse("[report]\ntitle = \"x\"\ncolour = \"red\"\n", "m.toml");
  EXPECT_THROW(ReportOptions::from_manifest(manifest.section("report")), ConfigError);
  const Manifest good =
      Manifest::parse("[report]\ntitle = \"x\"\npng = false\ndetector = \"cusum\"\n", "m.toml");
  const ReportOptions options = ReportOptions::from_manifest(good.section("report"));
  EXPECT_EQ(options.detector, "cusum");
  EXPECT_FALSE(options.png);
}

TEST_F(ReportStage, AFileGivenForAnotherRoleIsADataErrorNamingTheFileAndBothStages) {
  const auto inputs = testing::write_experiment(folder_);  // align, label, model, evaluate, attacks, detect
  const auto result = gnssguard::testing::run_tool(
      "gnssguard-report", {"--model", inputs[5].path.string(), "--out", output_.string()});
  EXPECT_EQ(result.exit_code, 3) << result.output;
  const auto lines = gnssguard::testing::non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_THAT(lines[0], HasSubstr(inputs[5].path.string()));
  EXPECT_THAT(lines[0], HasSubstr("written by stage 'detect', but given as --model (the output of train)"));
  EXPECT_FALSE(std::filesystem::exists(output_));
}

}  // namespace
}  // namespace gnssguard::report
