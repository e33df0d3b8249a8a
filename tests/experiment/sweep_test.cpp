// Sweeps: [sweep] axes expand into the right runs (grid and zip, ids, values, manifest order); a bad
// axis is one error naming it and its line; stages no axis changes are shared; and end to end on a
// small synthetic drive set: upstream stages run once, the table has one row per run with each
// run's evaluate.h5 values, seeds give different rows, a re-run runs nothing, a failing run is
// marked and the others finish, and --dry-run lists runs without writing.
#include "experiment/sweep.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "experiment/sweep_layout.hpp"
#include "experiment/sweep_summary.hpp"
#include "io/hdf5_reader.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

std::vector<SweepRun> expand(const std::string& text) {
  const Manifest manifest = Manifest::parse(text, "sweep.toml");
  const std::optional<SweepSpec> spec = read_sweep(manifest);
  if (!spec) throw std::runtime_error("no [sweep]");
  return expand_sweep(manifest, *spec);
}

/// The ConfigError that expanding `text` throws (fails the test when there is none).
ConfigError expansion_error(const std::string& text) {
  try {
    expand(text);
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", "", "");
}

const std::string kTrainOnly =
    "[experiment]\nname = \"s\"\nstages = [\"train\", \"evaluate\"]\n\n[train]\nepochs = 5\n\n";

TEST(SweepExpansion, GridGivesEveryCombinationWithTheFirstAxisSlowest) {
  const auto runs = expand(
      kTrainOnly + "[sweep.axes]\n\"train.hidden_units\" = [[20], [50]]\n\"train.seed\" = [1, 2, 3]\n");
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].id, "train.hidden_units=20,train.seed=1");
  EXPECT_EQ(runs[1].id, "train.hidden_units=20,train.seed=2");
  EXPECT_EQ(runs[5].id, "train.hidden_units=50,train.seed=3");
  EXPECT_EQ(runs[4].value_texts, (std::vector<std::string>{"50", "2"}));
  EXPECT_FALSE(runs[4].value_numbers[0].has_value());  // an array value is not a number column
  EXPECT_EQ(runs[4].value_numbers[1], 2.0);

  const Manifest run = Manifest::parse(runs[4].manifest_text, "run.toml");
  ManifestSection train = run.section("train");
  EXPECT_EQ(train.numbers("hidden_units", {}), std::vector<double>{50.0});
  EXPECT_EQ(train.integer("seed", 0), 2);
  EXPECT_EQ(train.integer("epochs", 0), 5);  // keys no axis sets are the sweep's
  EXPECT_FALSE(run.has_section("sweep"));
}

TEST(SweepExpansion, ZipTakesTheKthValueOfEveryAxis) {
  const auto runs =
      expand(kTrainOnly +
             "[sweep]\nmode = \"zip\"\n[sweep.axes]\n\"train.learning_rate\" = [0.01, 0.001, 0.0001]\n"
             "\"train.epochs\" = [10, 20, 40]\n");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[1].id, "train.learning_rate=0.001,train.epochs=20");
  EXPECT_EQ(runs[2].value_numbers[0], 0.0001);
  EXPECT_EQ(Manifest::parse(runs[2].manifest_text, "run.toml").section("train").integer("epochs", 0), 40);
}

TEST(SweepExpansion, AxesKeepTheManifestsOrderNotTheAlphabet) {
  const auto runs =
      expand(kTrainOnly +
             "[sweep.axes]\n\"train.seed\" = [7]\n\"train.epochs\" = [3]\n\"evaluate.seeds\" = [[1]]\n");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].id, "train.seed=7,train.epochs=3,evaluate.seeds=1");
}

TEST(SweepExpansion, NestedTablesAndLabelsNameTheRuns) {
  const auto runs = expand(
      "[experiment]\nstages = [\"label\", \"train\"]\n\n[train.search]\nhidden_units = [8, 64]\n\n"
      "[sweep.axes]\n\"label.features\" = [[\"can_speed_mps\", \"steering_deg\", \"accel_forward_mps2\"],\n"
      "                    [\"can_speed_mps\", \"steering_deg\", \"accel_forward_mps2\", \"dt_s\"]]\n"
      "\"train.search.max_trials\" = [2]\n"
      "[sweep.labels]\n\"label.features\" = [\"paper\", \"with_dt\"]\n");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].id, "label.features=with_dt,train.search.max_trials=2");
  const Manifest run = Manifest::parse(runs[1].manifest_text, "run.toml");
  EXPECT_EQ(run.section("label").strings("features", {}).back(), "dt_s");
  EXPECT_EQ(run.section("train").table("search").integer("max_trials", 0), 2);
}

TEST(SweepExpansion, UnknownAxisKeyNamesTheAxisItsLineAndTheStagesReason) {
  const ConfigError error =
      expansion_error(kTrainOnly + "[sweep.axes]\n\"train.hiden_units\" = [[20], [50]]\n");
  EXPECT_EQ(error.file(), "sweep.toml");
  EXPECT_EQ(error.dataset(), "sweep.axes.\"train.hiden_units\" (line 9)");
  EXPECT_NE(error.reason().find("unknown key"), std::string::npos) << error.reason();
}

TEST(SweepExpansion, WrongTypeOrRangeIsTheStagesOwnMessageForThatValue) {
  const ConfigError type =
      expansion_error(kTrainOnly + "[sweep.axes]\n\"train.learning_rate\" = [0.01, \"fast\"]\n");
  EXPECT_EQ(type.dataset(), "sweep.axes.\"train.learning_rate\" (line 9)");
  EXPECT_NE(type.reason().find("value fast"), std::string::npos) << type.reason();
  EXPECT_NE(type.reason().find("expected a number, found a string"), std::string::npos) << type.reason();

  const ConfigError range = expansion_error(kTrainOnly + "[sweep.axes]\n\"train.epochs\" = [10, -1]\n");
  EXPECT_NE(range.reason().find("-1 is outside"), std::string::npos) << range.reason();
  EXPECT_NE(range.reason().find("run train.epochs=-1"), std::string::npos) << range.reason();
}

TEST(SweepExpansion, AxisOnATableThatIsNoStageOrOnAStageNotRunIsAnError) {
  EXPECT_NE(expansion_error(kTrainOnly + "[sweep.axes]\n\"trian.epochs\" = [1]\n")
                .reason()
                .find("\"trian\" is not a stage"),
            std::string::npos);
  const ConfigError unused =
      expansion_error(kTrainOnly + "[sweep.axes]\n\"detect.gnss_error_m\" = [1.0, 1.5]\n");
  EXPECT_EQ(unused.dataset(), "sweep.axes.\"detect.gnss_error_m\" (line 9)");
  EXPECT_NE(unused.reason().find("not among experiment.stages"), std::string::npos) << unused.reason();
  EXPECT_NE(expansion_error(kTrainOnly + "[sweep.axes]\n\"experiment.name\" = [\"a\", \"b\"]\n")
                .reason()
                .find("only seed"),
            std::string::npos);
}

TEST(SweepExpansion, MalformedSweepTablesAreErrors) {
  EXPECT_NE(expansion_error(
                kTrainOnly +
                "[sweep]\nmode = \"zip\"\n[sweep.axes]\n\"train.epochs\" = [1, 2]\n\"train.seed\" = [1]\n")
                .reason()
                .find("one length"),
            std::string::npos);
  EXPECT_NE(
      expansion_error(kTrainOnly + "[sweep.axes]\n\"train.epochs\" = 5\n").reason().find("non-empty array"),
      std::string::npos);
  EXPECT_NE(
      expansion_error(kTrainOnly + "[sweep.axes]\n\"train.epochs\" = [5, 5]\n").reason().find("distinct"),
      std::string::npos);
  EXPECT_NE(expansion_error(kTrainOnly + "[sweep]\nmod = \"grid\"\n[sweep.axes]\n\"train.epochs\" = [5]\n")
                .dataset()
                .find("sweep.mod"),
            std::string::npos);
  EXPECT_NE(expansion_error(kTrainOnly + "[sweep]\n").reason().find("at least one axis"), std::string::npos);
  EXPECT_NE(expansion_error(
                kTrainOnly +
                "[sweep.axes]\n\"train.epochs\" = [5, 6]\n[sweep.labels]\n\"train.epochs\" = [\"five\"]\n")
                .reason()
                .find("expected 2 strings"),
            std::string::npos);
}

// A run's manifest is written to runs/<exp>/<run-id>/, where the sweep manifest's relative route
// and trace paths would not be found: they are made absolute, and a path naming no file is kept as
// written so that the stage's error shows it.
TEST(SweepExpansion, RunManifestsNameRouteAndTraceFilesByAbsolutePath) {
  testing::ScratchDir dir("sweep paths");
  fs::create_directories(dir / "study/routes");
  std::ofstream(dir / "study/routes/exit.kml") << "<kml/>";
  std::ofstream(dir / "study/trace.csv") << "latitude,longitude\n";
  const std::string text =
      "[experiment]\nname = \"s\"\nstages = [\"attack-inject\", \"detect\"]\n\n"
      "[[attack-inject.scenario]]\nname = \"a\"\ntype = \"route\"\nroute = \"routes/exit.kml\"\n\n"
      "[[attack-inject.scenario]]\nname = \"b\"\ntype = \"route\"\nroute = \"routes/missing.kml\"\n\n"
      "[[detect.trace]]\nfile = \"trace.csv\"\nsegment = 0\n\n"
      "[sweep.axes]\n\"detect.equal_false_alarm_per_hour\" = [[1.0], [10.0]]\n";
  const Manifest manifest = Manifest::parse(text, (dir / "study/sweep.toml").string());
  const auto runs = expand_sweep(manifest, *read_sweep(manifest));
  ASSERT_EQ(runs.size(), 2u);
  const Manifest run = Manifest::parse(runs[0].manifest_text, (dir / "elsewhere/manifest.toml").string());
  const toml::array& scenarios = *run.root()["attack-inject"]["scenario"].as_array();
  EXPECT_EQ(*scenarios[0].as_table()->get_as<std::string>("route"), (dir / "study/routes/exit.kml").string());
  EXPECT_EQ(*scenarios[1].as_table()->get_as<std::string>("route"), "routes/missing.kml");
  EXPECT_EQ(**run.root()["detect"]["trace"][0]["file"].as_string(), (dir / "study/trace.csv").string());
}

/// The stages per_run_stages says vary, for a sweep manifest `text`.
std::set<std::string> per_run_of(const std::string& text) {
  const Manifest manifest = Manifest::parse(text, "sweep.toml");
  const auto runs = expand_sweep(manifest, *read_sweep(manifest));
  std::vector<Manifest> manifests;
  for (const auto& run : runs) manifests.push_back(Manifest::parse(run.manifest_text, "run.toml"));
  std::vector<RunStageSettings> settings;
  for (const auto& run_manifest : manifests)
    settings.push_back({&run_manifest, read_experiment(run_manifest, {}).seed});
  return per_run_stages(read_experiment(manifests.front(), {}), settings);
}

const std::string kAllStages =
    "[experiment]\nname = \"s\"\nstages = [\"synth\", \"ingest\", \"align\", \"label\", \"train\", "
    "\"evaluate\", \"attack-inject\", "
    "\"detect\", \"report\"]\n\n";

TEST(SweepLayout, OnlyTheSweptStageAndWhatReadsItRunPerRun) {
  using Stages = std::set<std::string>;
  EXPECT_EQ(per_run_of(kAllStages + "[sweep.axes]\n\"train.seed\" = [1, 2]\n"),
            (Stages{"train", "evaluate", "detect", "report"}));
  EXPECT_EQ(per_run_of(kAllStages + "[sweep.axes]\n\"detect.gnss_error_m\" = [1.0, 2.0]\n"),
            (Stages{"detect", "report"}));
  // attack-inject reads align.h5 only, so a label axis leaves it shared.
  EXPECT_EQ(per_run_of(kAllStages + "[sweep.axes]\n\"label.gap_policy\" = [\"drop\", \"keep\"]\n"),
            (Stages{"label", "train", "evaluate", "detect", "report"}));
  // Every stage records the experiment seed in its provenance: nothing can be shared.
  EXPECT_EQ(per_run_of(kAllStages + "[sweep.axes]\n\"experiment.seed\" = [1, 2]\n").size(), 9u);
  // One value differing from the manifest's own still changes nothing between runs.
  EXPECT_TRUE(per_run_of(kAllStages + "[train]\nepochs = 9\n[sweep.axes]\n\"train.epochs\" = [3]\n").empty());
}

TEST(SweepSummary, CsvHasOneRowPerRunAndLeavesMissingResultsEmpty) {
  SweepTable table;
  table.axis_keys = {"train.hidden_units", "label.features"};
  table.rows.push_back({"a",
                        RunStatus::ok,
                        "",
                        0,
                        {"20", "x,y"},
                        {20.0, std::nullopt},
                        {{"test_mae_m", 0.25}, {"best_epoch", 7}}});
  table.rows.push_back({"b", RunStatus::failed, "train", 3, {"50", "z"}, {50.0, std::nullopt}, {}});
  EXPECT_EQ(format_sweep_csv(table),
            "run,status,failed_stage,exit_code,train.hidden_units,label.features,test_mae_m,best_epoch\n"
            "a,ok,,0,20,\"x,y\",0.25,7\n"
            "b,failed,train,3,50,z,,\n");
  EXPECT_EQ(table.numeric_axes(), std::vector<std::size_t>{0});
}

// ---- End to end on a small synthetic drive set --------------------------------------------------

/// synth -> ingest -> align -> label -> train -> evaluate on two one-minute segments, a few epochs.
std::string small_experiment(const std::string& name) {
  return "[experiment]\nname = \"" + name +
         "\"\nseed = 1\nstages = [\"synth\", \"ingest\", \"align\", \"label\", \"train\", \"evaluate\"]\n\n"
         "[synth]\nsegments = 2\nsegments_per_route = 2\nduration_s = 40\n\n"
         "[label]\nsplit = \"fractions\"\n\n"
         "[train]\nhidden_units = [4]\nepochs = 3\nbatch_size = 64\n\n"
         "[evaluate]\nseeds = []\nlatency_steps = 10\n\n";
}

fs::path write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

testing::CommandResult run_sweep_tool(const fs::path& manifest, const fs::path& runs,
                                      const std::vector<std::string>& extra = {}) {
  std::vector<std::string> arguments = {"run", manifest.string(), "--out", runs.string(), "--threads", "1"};
  arguments.insert(arguments.end(), extra.begin(), extra.end());
  return testing::run_tool("gnssguard", arguments);
}

std::size_t count_of(const std::string& text, const std::string& pattern) {
  const std::regex expression(pattern);
  return static_cast<std::size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), expression), std::sregex_iterator()));
}

/// Rows of a CSV file; a quoted field may hold commas and doubled quotes.
std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.emplace_back();
      } else {
        fields.back() += c;
      }
    }
    rows.push_back(fields);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

class TrainSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("sweep");
    manifest_ =
        write_file(dir_->path() / "train-sweep.toml",
                   small_experiment("train-sweep") +
                       "[sweep.axes]\n\"train.hidden_units\" = [[4], [6]]\n\"train.seed\" = [1, 2]\n");
    first_ = run_sweep_tool(manifest_, dir_->path() / "runs");
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path run_dir() { return dir_->path() / "runs/train-sweep"; }
  static testing::ScratchDir* dir_;
  static fs::path manifest_;
  static testing::CommandResult first_;
};
testing::ScratchDir* TrainSweep::dir_ = nullptr;
fs::path TrainSweep::manifest_;
testing::CommandResult TrainSweep::first_;

TEST_F(TrainSweep, UpstreamStagesRunOnceAndTrainAndEvaluateOncePerRun) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  for (const char* stage : {"synth", "ingest", "align", "label"}) {
    EXPECT_EQ(count_of(first_.output, std::string("\\] ") + stage + ": running"), 1u) << stage << "\n"
                                                                                      << first_.output;
    EXPECT_EQ(count_of(first_.output, std::string("shared \\[\\d/4\\] ") + stage + ": running"), 1u) << stage;
  }
  EXPECT_EQ(count_of(first_.output, "\\] train: running"), 4u) << first_.output;
  EXPECT_EQ(count_of(first_.output, "\\] evaluate: running"), 4u) << first_.output;
  EXPECT_NE(first_.output.find("run 4/4 train.hidden_units=6,train.seed=2"), std::string::npos)
      << first_.output;
  // Upstream outputs exist once, in the experiment folder; each run folder holds its own stages only.
  EXPECT_TRUE(fs::exists(run_dir() / "label.h5"));
  for (const char* id : {"train.hidden_units=4,train.seed=1", "train.hidden_units=6,train.seed=2"}) {
    EXPECT_TRUE(fs::exists(run_dir() / id / "model.h5")) << id;
    EXPECT_TRUE(fs::exists(run_dir() / id / "evaluate.h5")) << id;
    EXPECT_FALSE(fs::exists(run_dir() / id / "label.h5")) << id;
    const auto train_inputs = Hdf5Reader(run_dir() / id / "model.h5").strings_attribute("/", "input_paths");
    ASSERT_EQ(train_inputs.size(), 1u);
    EXPECT_EQ(fs::path(train_inputs[0]), run_dir() / "label.h5") << "train reads the shared label.h5";
  }
}

TEST_F(TrainSweep, EachRunFolderHoldsItsOwnManifestWithItsAxisValues) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const Manifest run = Manifest::load(run_dir() / "train.hidden_units=6,train.seed=1/manifest.toml");
  ManifestSection train = run.section("train");
  EXPECT_EQ(train.numbers("hidden_units", {}), std::vector<double>{6.0});
  EXPECT_EQ(train.integer("seed", 0), 1);
  EXPECT_EQ(Hdf5Reader(run_dir() / "train.hidden_units=6,train.seed=1/model.h5")
                .string_attribute("/model", "hidden_units"),
            "6");
}

TEST_F(TrainSweep, SummaryHasOneRowPerRunWithThatRunsEvaluateValues) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const auto csv = read_csv(run_dir() / "sweep.csv");
  ASSERT_EQ(csv.size(), 5u);
  const auto& header = csv[0];
  EXPECT_EQ(header[3], "exit_code");
  EXPECT_EQ(header[4], "train.hidden_units");
  EXPECT_EQ(header[5], "train.seed");
  for (std::size_t r = 1; r < csv.size(); ++r) {
    const std::string& id = csv[r][0];
    EXPECT_EQ(csv[r][1], "ok");
    EXPECT_EQ(csv[r][3], "0");
    EXPECT_EQ(id, "train.hidden_units=" + csv[r][4] + ",train.seed=" + csv[r][5]);
    const Hdf5Reader evaluation(run_dir() / id / "evaluate.h5");
    const Eigen::MatrixXd test = evaluation.read_matrix("/metrics/test");
    EXPECT_EQ(evaluation.read_strings("/metrics/test_methods")[0], "lstm");
    EXPECT_DOUBLE_EQ(std::stod(csv[r][column(header, "test_mae_m")]), test(0, 0)) << id;
    EXPECT_DOUBLE_EQ(std::stod(csv[r][column(header, "test_max_m")]), test(0, 2)) << id;
    const Hdf5Reader model(run_dir() / id / "model.h5");
    EXPECT_EQ(std::stod(csv[r][column(header, "best_epoch")]),
              static_cast<double>(model.integer_attribute("/training", "best_epoch")));
  }
  const Hdf5Reader h5(run_dir() / "sweep.h5");
  EXPECT_EQ(h5.read_strings("/runs/id").size(), 4u);
  EXPECT_EQ(h5.read_strings("/axes/train.seed"), (std::vector<std::string>{"1", "2", "1", "2"}));
  const auto names = h5.strings_attribute("/table", "names");
  ASSERT_EQ(names[0], "train.seed");  // the one numeric axis (hidden_units values are arrays)
  const Eigen::MatrixXd table = h5.read_matrix("/table", static_cast<Eigen::Index>(names.size()));
  EXPECT_DOUBLE_EQ(table(3, 0), 2.0);
  EXPECT_DOUBLE_EQ(table(3, static_cast<Eigen::Index>(column(names, "test_mae_m"))),
                   std::stod(csv[4][column(header, "test_mae_m")]));
}

TEST_F(TrainSweep, TheSeedAxisGivesDifferentModelsAndRows) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  const auto csv = read_csv(run_dir() / "sweep.csv");
  const std::size_t mae = column(csv[0], "test_mae_m");
  EXPECT_NE(csv[1][mae], csv[2][mae]);  // hidden 4, seeds 1 and 2
  EXPECT_NE(csv[3][mae], csv[4][mae]);  // hidden 6, seeds 1 and 2
  const Eigen::VectorXd seed1 =
      Hdf5Reader(run_dir() / "train.hidden_units=4,train.seed=1/model.h5").read_vector("/model/parameters");
  const Eigen::VectorXd seed2 =
      Hdf5Reader(run_dir() / "train.hidden_units=4,train.seed=2/model.h5").read_vector("/model/parameters");
  ASSERT_EQ(seed1.size(), seed2.size());
  EXPECT_NE(seed1, seed2);
}

TEST_F(TrainSweep, ReRunningTheFinishedSweepRunsNothingAndWritesTheSameTable) {
  ASSERT_EQ(first_.exit_code, 0) << first_.output;
  std::ifstream before_file(run_dir() / "sweep.csv");
  const std::string before((std::istreambuf_iterator<char>(before_file)), std::istreambuf_iterator<char>());
  const auto again = run_sweep_tool(manifest_, dir_->path() / "runs");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output.find("running"), std::string::npos) << again.output;
  EXPECT_EQ(count_of(again.output, ": up to date"), 4u + 4u * 2u) << again.output;
  std::ifstream after_file(run_dir() / "sweep.csv");
  const std::string after((std::istreambuf_iterator<char>(after_file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(after, before);
}

TEST(SweepRun, DryRunListsEveryRunAndWritesNothing) {
  testing::ScratchDir dir("sweep-dry");
  const fs::path manifest =
      write_file(dir / "dry.toml", small_experiment("dry") + "[sweep.axes]\n\"train.epochs\" = [1, 2, 3]\n");
  const auto result = run_sweep_tool(manifest, dir / "runs", {"--dry-run"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("sweep dry: 3 runs (grid over train.epochs)"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("run 3/3 train.epochs=3"), std::string::npos) << result.output;
  EXPECT_EQ(count_of(result.output, "run \\d/3 \\[1/2\\] train: would run"), 3u) << result.output;
  EXPECT_EQ(count_of(result.output, "shared \\[\\d/4\\] \\S+: would run"), 4u) << result.output;
  EXPECT_FALSE(fs::exists(dir / "runs"));
}

TEST(SweepRun, BadAxisStopsBeforeAnyStageWithOneLineAndExitTwo) {
  testing::ScratchDir dir("sweep-bad");
  const std::string base = small_experiment("bad");
  const fs::path manifest =
      write_file(dir / "bad.toml", base + "[sweep.axes]\n\"train.batch_size\" = [32, 0]\n");
  const auto axis_line = std::count(base.begin(), base.end(), '\n') + 2;
  const auto result = run_sweep_tool(manifest, dir / "runs");
  EXPECT_EQ(result.exit_code, 2);
  const auto lines = testing::non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_NE(lines[0].find(fmt::format("sweep.axes.\"train.batch_size\" (line {}): value 0 (run "
                                      "train.batch_size=0): train.batch_size: 0 is outside",
                                      axis_line)),
            std::string::npos)
      << lines[0];
  EXPECT_FALSE(fs::exists(dir / "runs"));
}

TEST(SweepRun, AFailingRunIsMarkedFailedAndTheOthersStillFinish) {
  testing::ScratchDir dir("sweep-fail");
  // label.train_count is checked against the data only when label runs: the second run fails there.
  const std::string text = std::regex_replace(small_experiment("fail"), std::regex("split = \"fractions\""),
                                              "split = \"counts\"\nvalidation_count = 100");
  const fs::path manifest =
      write_file(dir / "fail.toml", text + "[sweep.axes]\n\"label.train_count\" = [200, 1000000, 300]\n");
  const auto result = run_sweep_tool(manifest, dir / "runs");
  // label rejects the count as a configuration error: the sweep exits with label's own code, 2.
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("run 2/3 label.train_count=1000000: failed at label (exit 2)"),
            std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("run 3/3 [3/3] evaluate: done"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("1 of 3 runs failed (label.train_count=1000000)"), std::string::npos)
      << result.output;
  const auto csv = read_csv(dir / "runs/fail/sweep.csv");
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[2][1], "failed");
  EXPECT_EQ(csv[2][2], "label");
  EXPECT_EQ(csv[2][column(csv[0], "exit_code")], "2");
  EXPECT_EQ(csv[1][column(csv[0], "exit_code")], "0");
  EXPECT_EQ(csv[1][1], "ok");
  EXPECT_EQ(csv[3][1], "ok");
  EXPECT_FALSE(csv[3][column(csv[0], "test_mae_m")].empty());
  EXPECT_TRUE(csv[2][column(csv[0], "test_mae_m")].empty());
}

}  // namespace
}  // namespace gnssguard
