// The bad-values corpus: for every stage, manifest values of the wrong type, out of range, or that
// do not fit the data they meet (an onset after the last fix, a segment past the drive, a route
// longer than the drive, a split larger than the samples, a window longer than the training split).
// Each case is a manifest snippet run through its stage on good outputs of the real segment, with
// the words its one error line must hold besides the manifest path: the key and the problem.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "stage/stage_registry.hpp"
#include "support/test_support.hpp"

namespace gnssguard::testing {

namespace fs = std::filesystem;

/// Good outputs of every stage on the real segment (one `gnssguard run`), the inputs of the cases.
struct GoodRun {
  fs::path folder;  ///< runs/<name>: ingest.h5, align.h5, label.h5, model.h5, evaluate.h5, attacks.h5
  fs::path file(const std::string& name) const { return folder / name; }
};

/// One stage run: the executable, its arguments, and the output it must not leave behind.
struct BadValueRun {
  std::string tool;
  std::vector<std::string> arguments;
  fs::path output;
};

/// The smallest manifest that gives each of `stages` its inputs on the real segment: two epochs, one
/// evaluation seed, one jump.
inline std::string good_run_manifest(const std::vector<std::string>& stages) {
  std::string listed;
  for (const std::string& stage : stages) listed += (listed.empty() ? "\"" : ", \"") + stage + "\"";
  return "[experiment]\nname = \"good\"\nstages = [" + listed +
         "]\n\n[label]\nsplit = \"fractions\"\n\n[train]\nepochs = 2\n\n[evaluate]\nseeds = [1]\n"
         "latency_steps = 10\n\n[[attack-inject.scenario]]\ntype = \"jump\"\nonset_s = 20.0\n";
}

/// A suite whose cases all start from one good run of `Suite::good_run_stages()` on the real segment,
/// made once per process (these suites run as one process each: tests/CMakeLists.txt). `Base` is
/// ::testing::Test or a ::testing::TestWithParam.
template <class Suite, class Base = ::testing::Test>
class GoodRunSuite : public Base {
 protected:
  static void SetUpTestSuite() {
    if (!real_data_missing().empty()) return;
    scratch_ = new ScratchDir(Suite::scratch_label());
    manifest_ = scratch_->path() / "good.toml";
    std::ofstream(manifest_) << good_run_manifest(Suite::good_run_stages());
    good_run_ =
        run_tool("gnssguard", {"run", manifest_.string(), "--out", (scratch_->path() / "runs").string(),
                               "--data-root", real_data_root().string()});
    good_.folder = scratch_->path() / "runs/good";
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  void SetUp() override {
    GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
    ASSERT_EQ(good_run_.exit_code, 0) << "the good outputs were not made: " << good_run_.output;
  }

  static inline ScratchDir* scratch_ = nullptr;
  static inline fs::path manifest_;
  static inline GoodRun good_;
  static inline CommandResult good_run_;
};

/// How each stage's executable is called on the good outputs with `manifest`, writing into `out`:
/// every input role of the stage's registry row whose file the good run has (report's detect.h5 is
/// not made), and ingest's data folder from the real segment.
inline BadValueRun bad_value_run(const std::string& stage, const GoodRun& good, const fs::path& manifest,
                                 const fs::path& out) {
  std::vector<std::string> arguments;
  for (const InputRole& role : stage_row(stage).inputs) {
    const fs::path file = role.from_data_root ? real_data_root() : good.file(role.file_name);
    std::error_code error;
    if (fs::exists(file, error)) arguments.insert(arguments.end(), {input_role_option(role), file.string()});
  }
  std::string output_name = stage + ".h5";
  if (stage == "synth") output_name = "synthetic tree";
  if (stage == "report") output_name = "report";
  const fs::path output = out / output_name;
  arguments.insert(arguments.end(), {"--out", output.string(), "--manifest", manifest.string()});
  return {"gnssguard-" + stage, arguments, output};
}

struct BadValueCase {
  std::string name;
  std::string stage;
  /// The manifest; "{folder}" stands for the case folder (for files a case writes there).
  std::string manifest;
  /// Words the error line must hold besides the manifest path: the key (with its line) and the problem.
  std::vector<std::string> expected_words;
  /// Writes the extra files the manifest names (a route file) into the case folder.
  std::function<void(const fs::path& folder)> prepare = {};
};

/// How gtest (and so ctest's test list) shows a case: its name, not its manifest.
inline void PrintTo(const BadValueCase& bad, std::ostream* out) { *out << bad.name; }

/// A straight CSV route of `points` vertices 1 m apart (where it lies does not matter with onset_s).
inline void write_straight_route(const fs::path& file, int points) {
  std::ofstream out(file);
  out << "lat,lon\n";
  for (int k = 0; k < points; ++k) out << 37.0 + k * 9e-6 << ",-122.0\n";
}

inline std::vector<BadValueCase> bad_value_cases() {
  std::vector<BadValueCase> cases;
  const auto add = [&](std::string name, std::string stage, std::string manifest,
                       std::vector<std::string> words) {
    cases.push_back({std::move(name), std::move(stage), std::move(manifest), std::move(words)});
  };
  // synth
  add("SynthSegmentsWrongType", "synth", "[synth]\nsegments = \"six\"\n",
      {"synth.segments (line 2)", "expected an integer"});
  add("SynthDurationOutOfRange", "synth", "[synth]\nduration_s = 1.0\n",
      {"synth.duration_s (line 2)", "outside [5, 3600]"});
  // ingest
  add("IngestOnBadSegmentWrongType", "ingest", "[ingest]\non_bad_segment = true\n",
      {"ingest.on_bad_segment (line 2)", "expected a string"});
  // align
  add("AlignLatencyOutOfRange", "align", "[align]\nlatency_s = 5.0\n",
      {"align.latency_s (line 2)", "5 is outside [-1, 1]"});
  add("AlignNominalStepWrongType", "align", "[align]\nnominal_step_s = \"0.1\"\n",
      {"align.nominal_step_s (line 2)", "expected a number"});
  // label
  add("LabelFeaturesWrongType", "label", "[label]\nfeatures = \"can_speed_mps\"\n",
      {"label.features (line 2)", "expected an array of strings"});
  add("LabelEarthRadiusOutOfRange", "label", "[label]\nearth_radius_m = 1.0\n",
      {"label.earth_radius_m (line 2)", "outside"});
  add("LabelTrainCountLargerThanTheSamples", "label",
      "[label]\nsplit = \"counts\"\ntrain_count = 5000\nvalidation_count = 10\n",
      {"label.train_count", "5000", "559"});
  add("LabelSegmentSplitOnOneSegment", "label", "[label]\nsplit = \"segments\"\n",
      {"label.split", "1 segments"});
  // train
  add("TrainEpochsOutOfRange", "train", "[train]\nepochs = 0\n",
      {"train.epochs (line 2)", "0 is outside [1, 100000]"});
  add("TrainHiddenUnitsWrongType", "train", "[train]\nhidden_units = \"fifty\"\n",
      {"train.hidden_units (line 2)", "expected an array of numbers"});
  add("TrainLossNotAllowed", "train", "[train]\nloss = \"l3\"\n",
      {"train.loss (line 2)", "\"l3\" is not one of"});
  add("TrainWindowLongerThanTheTrainingSplit", "train", "[train]\nwindow = 900\nepochs = 1\n",
      {"train.window (line 2)", "900"});
  // evaluate
  add("EvaluateSeedsOutOfRange", "evaluate", "[evaluate]\nseeds = [-1]\n",
      {"evaluate.seeds (line 2)", "-1 is outside"});
  add("EvaluateHistogramBinsWrongType", "evaluate", "[evaluate]\nhistogram_bins = 2.5\n",
      {"evaluate.histogram_bins (line 2)", "expected an integer"});
  // attack-inject
  add("AttackOnsetAfterTheLastFix", "attack-inject",
      "[[attack-inject.scenario]]\ntype = \"jump\"\nonset_s = 500.0\n",
      {"attack-inject.scenario[0].onset_s (line 3)", "onset 500 s is past the last fix of segment 0"});
  add("AttackOnsetListWithOneValueAfterTheLastFix", "attack-inject",
      "[[attack-inject.scenario]]\ntype = \"jump\"\nonset_s = 20.0\n\n[[attack-inject.scenario]]\ntype = "
      "\"drift\"\nonset_s = [10.0, 90.0]\n",
      {"attack-inject.scenario[1].onset_s (line 7)", "onset 90 s is past the last fix"});
  add("AttackSegmentPastTheDrive", "attack-inject",
      "[[attack-inject.scenario]]\ntype = \"jump\"\nsegment = 3\n",
      {"attack-inject.scenario[0].segment (line 3)", "segment 3 does not exist (align.h5 has 1)"});
  add("AttackNegativeOnset", "attack-inject", "[[attack-inject.scenario]]\ntype = \"jump\"\nonset_s = -1.0\n",
      {"attack-inject.scenario[0].onset_s (line 3)", "expected a finite value >= 0, got -1"});
  add("AttackTurnTimeZero", "attack-inject",
      "[[attack-inject.scenario]]\ntype = \"wrong_turn\"\nturn_s = 0.0\n",
      {"attack-inject.scenario[0].turn_s (line 3)", "expected a finite value > 0, got 0"});
  add("AttackUnknownType", "attack-inject", "[[attack-inject.scenario]]\ntype = \"teleport\"\n",
      {"attack-inject.scenario[0].type (line 2)", "unknown attack type 'teleport'"});
  add("AttackOffsetWrongType", "attack-inject",
      "[[attack-inject.scenario]]\ntype = \"jump\"\noffset_m = \"ten\"\n",
      {"attack-inject.scenario[0].offset_m (line 3)", "expected a number"});
  cases.push_back({"AttackNaiveRouteLongerThanTheDrive",
                   "attack-inject",
                   "[[attack-inject.scenario]]\ntype = \"route\"\nroute = \"{folder}/long "
                   "route.csv\"\nroute_mode = \"naive\"\nonset_s = 30.0\n",
                   {"attack-inject.scenario[0].route (line 3)", "the route has 800 vertices (one per fix)"},
                   [](const fs::path& folder) { write_straight_route(folder / "long route.csv", 800); }});
  cases.push_back({"AttackTrueSpeedRouteLongerThanTheDrive",
                   "attack-inject",
                   "[[attack-inject.scenario]]\ntype = \"route\"\nroute = \"{folder}/long "
                   "route.csv\"\nroute_mode = \"true_speed\"\nonset_s = 30.0\n",
                   {"attack-inject.scenario[0].route (line 3)", "m long but the car drives only"},
                   [](const fs::path& folder) { write_straight_route(folder / "long route.csv", 5000); }});
  // detect
  add("DetectWindowOutOfRange", "detect", "[detect]\nwindow_s = 0.0\n",
      {"detect.window_s (line 2)", "0 is outside [0.1, 60]"});
  add("DetectUnknownDetector", "detect", "[detect]\ndetectors = [\"oracle\"]\n",
      {"detect.detectors (line 2)", "\"oracle\" is not one of"});
  add("DetectRocPointsWrongType", "detect", "[detect]\nroc_points = \"many\"\n",
      {"detect.roc_points (line 2)", "expected an integer"});
  add("DetectNegativeFalseAlarmBudget", "detect", "[detect]\nequal_false_alarm_per_hour = [-1.0]\n",
      {"detect.equal_false_alarm_per_hour (line 2)", "-1 is outside"});
  // report
  add("ReportPngWrongType", "report", "[report]\npng = \"yes\"\n",
      {"report.png (line 2)", "expected true or false"});
  return cases;
}

}  // namespace gnssguard::testing
