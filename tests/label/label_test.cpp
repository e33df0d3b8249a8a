// The label table on the real segment: Haversine targets, gap policies, splits and train-only scaling.
#include "label/label.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "align/align.hpp"
#include "core/error.hpp"
#include "core/manifest.hpp"
#include "ingest/segment_reader.hpp"
#include "support/test_support.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard {
namespace {

std::vector<AlignedSegment> real_aligned() {
  AlignedSegmentSummary summary;
  return {align_segment(read_segment(testing::real_segment_dir()), AlignOptions{}, summary)};
}

TEST(MakeLabels, KeepingGapsGivesEveryStepFromPointEightOneToThreeNinetyNineMetres) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  LabelOptions options;
  options.gap_policy = LabelGapPolicy::keep;
  const LabelSet labels = make_labels(real_aligned(), options, "m.toml");
  ASSERT_EQ(labels.size(), 578);
  EXPECT_NEAR(labels.target_step_m.minCoeff(), 0.81, 0.005);
  EXPECT_NEAR(labels.target_step_m.maxCoeff(), 3.99, 0.005);
  EXPECT_EQ(std::count(labels.gap.begin(), labels.gap.end(), 1), 19);
}

TEST(MakeLabels, DroppingGapsRemovesTheNineteenDoubleSteps) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const LabelSet labels = make_labels(real_aligned(), LabelOptions{}, "m.toml");
  EXPECT_EQ(labels.size(), 559);
  EXPECT_EQ(labels.gap_steps_dropped, 19u);
  EXPECT_LT(labels.target_step_m.maxCoeff(), 2.1);
  EXPECT_EQ(labels.feature_names,
            (std::vector<std::string>{"can_speed_mps", "steering_deg", "accel_forward_mps2"}));
}

TEST(MakeLabels, TargetIsTheHaversineDistanceToTheNextFix) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const auto segments = real_aligned();
  const LabelSet labels = make_labels(segments, LabelOptions{}, "m.toml");
  const auto i = labels.fix_index[42];
  const AlignedSegment& s = segments[0];
  // An independent value: the great-circle arc from the straight chord between the two fixes on
  // a sphere of radius 6371008.8 m (IUGG R1), not the implementation's Haversine.
  const double radius_m = 6371008.8;
  const auto on_sphere = [&](Eigen::Index k) -> Eigen::Vector3d {
    const double lat = s.lat_deg[k] * M_PI / 180.0, lon = s.lon_deg[k] * M_PI / 180.0;
    return Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)) *
           radius_m;
  };
  const double chord_m = (on_sphere(i + 1) - on_sphere(i)).norm();
  const double arc_m = 2.0 * radius_m * std::asin(chord_m / (2.0 * radius_m));
  EXPECT_GT(arc_m, 0.5);  // a real step of a moving car, not two equal fixes
  EXPECT_NEAR(labels.target_step_m[42], arc_m, 1e-6);
  EXPECT_DOUBLE_EQ(labels.features(42, 0), s.can_speed_mps[i]);
}

TEST(MakeLabels, CountSplitIsChronologicalAndTheRestIsTest) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  LabelOptions options;
  options.split = LabelSplit::counts;
  options.train_count = 300;
  options.validation_count = 100;
  const LabelSet labels = make_labels(real_aligned(), options, "m.toml");
  EXPECT_EQ(labels.count(kSplitTrain), 300u);
  EXPECT_EQ(labels.count(kSplitValidation), 100u);
  EXPECT_EQ(labels.count(kSplitTest), 159u);
  EXPECT_EQ(labels.split[299], kSplitTrain);
  EXPECT_EQ(labels.split[300], kSplitValidation);
}

TEST(MakeLabels, AskingForMoreSamplesThanThereAreNamesTheKey) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  LabelOptions options;
  options.split = LabelSplit::counts;
  try {
    make_labels(real_aligned(), options, "paper.toml");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              "paper.toml: label.train_count: train_count 4500 + validation_count 1487 exceeds the 559 "
              "samples available");
  }
}

TEST(MakeLabels, NormalisationUsesTheTrainingSplitOnly) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  LabelOptions options;
  options.split = LabelSplit::counts;
  options.train_count = 100;
  options.validation_count = 100;
  const LabelSet labels = make_labels(real_aligned(), options, "m.toml");
  const Eigen::MatrixXd train = labels.features.topRows(100);
  EXPECT_EQ(labels.normalization_min, train.colwise().minCoeff().transpose());
  EXPECT_EQ(labels.normalization_max, train.colwise().maxCoeff().transpose());
  EXPECT_NE(labels.normalization_max, labels.features.colwise().maxCoeff().transpose());
}

TEST(MakeLabels, SegmentSplitNeverPutsASegmentInTwoSplits) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  auto segments = real_aligned();
  segments.push_back(segments[0]);
  segments.push_back(segments[0]);
  LabelOptions options;
  options.split = LabelSplit::segments;
  options.train_fraction = 0.34;
  options.validation_fraction = 0.33;
  const LabelSet labels = make_labels(segments, options, "m.toml");
  for (Eigen::Index i = 0; i < labels.size(); ++i) EXPECT_EQ(labels.split[i], labels.segment[i]);
}

// Four copies of the real segment as if from three cars' route folders.
std::vector<AlignedSegment> segments_of_cars() {
  const AlignedSegment real = real_aligned()[0];
  std::vector<AlignedSegment> segments;
  for (const std::string folder : {"data/Chunk_1/000000000000000c|2019-06-03--16-00-00/0",
                                   "data/Chunk_1/000000000000000a|2019-06-03--18-00-00/0",
                                   "data/Chunk_1/000000000000000b|2019-06-03--20-00-00/0",
                                   "data/Chunk_1/000000000000000a|2019-06-03--22-00-00/1"}) {
    segments.push_back(real);
    segments.back().source = folder;
  }
  return segments;
}

LabelOptions source_split(std::vector<std::string> train, std::vector<std::string> validation,
                          std::vector<std::string> test) {
  LabelOptions options;
  options.split = LabelSplit::sources;
  options.train_sources = std::move(train);
  options.validation_sources = std::move(validation);
  options.test_sources = std::move(test);
  return options;
}

std::string config_error_of(const std::vector<AlignedSegment>& segments, const LabelOptions& options) {
  try {
    make_labels(segments, options, "m.toml");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

TEST(MakeLabels, SourceSplitPutsEachCarsWholeSegmentsIntoItsSplit) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const LabelSet labels = make_labels(
      segments_of_cars(),
      source_split({"/000000000000000a|"}, {"/000000000000000b|"}, {"/000000000000000c|"}), "m.toml");
  const std::vector<std::int64_t> split_of_segment = {kSplitTest, kSplitTrain, kSplitValidation, kSplitTrain};
  for (Eigen::Index i = 0; i < labels.size(); ++i)
    EXPECT_EQ(labels.split[i], split_of_segment[labels.segment[i]]) << i;
  EXPECT_EQ(labels.count(kSplitTrain), 2 * labels.count(kSplitTest));
}

TEST(MakeLabels, SourceSplitRefusesASegmentOfNoSplitOrOfTwo) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const std::string none =
      config_error_of(segments_of_cars(), source_split({"000a|"}, {"000b|"}, {"does-not-occur"}));
  EXPECT_NE(none.find("000000000000000c"), std::string::npos) << none;
  EXPECT_NE(none.find("matches none"), std::string::npos) << none;
  const std::string two =
      config_error_of(segments_of_cars(), source_split({"000a|"}, {"000b|", "Chunk_1"}, {"000c|"}));
  EXPECT_NE(two.find("label.validation_sources"), std::string::npos) << two;
}

TEST(MakeLabels, SourceSplitWithAnEmptySplitNamesItsKey) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  auto segments = segments_of_cars();
  segments.erase(segments.begin());  // no segment of car c is left for the test split
  const std::string empty = config_error_of(segments, source_split({"000a|"}, {"000b|"}, {"000c|", "000d|"}));
  EXPECT_NE(empty.find("label.test_sources"), std::string::npos) << empty;
  EXPECT_NE(empty.find("empty"), std::string::npos) << empty;
}

TEST(LabelOptions, SourceListsNeedTheSourcesSplitAndTheSplitNeedsEveryList) {
  Manifest without = Manifest::parse(
      "[label]\nsplit = \"sources\"\ntrain_sources = [\"a\"]\ntest_sources = [\"c\"]\n", "m.toml");
  EXPECT_THROW(LabelOptions::from_manifest(without.section("label")), ConfigError);
  Manifest stray = Manifest::parse("[label]\nsplit = \"fractions\"\ntrain_sources = [\"a\"]\n", "m.toml");
  EXPECT_THROW(LabelOptions::from_manifest(stray.section("label")), ConfigError);
  Manifest full = Manifest::parse(
      "[label]\nsplit = \"sources\"\ntrain_sources = [\"a\"]\nvalidation_sources = [\"b\"]\ntest_sources = "
      "[\"c\"]\n",
      "m.toml");
  EXPECT_EQ(LabelOptions::from_manifest(full.section("label")).validation_sources,
            std::vector<std::string>{"b"});
}

TEST(LabelOptions, ModesAreParsedOnceIntoEnumsAndAnUnknownNameListsTheAllowedOnes) {
  Manifest manifest = Manifest::parse("[label]\nsplit = \"segments\"\ngap_policy = \"keep\"\n", "m.toml");
  const LabelOptions options = LabelOptions::from_manifest(manifest.section("label"));
  EXPECT_EQ(options.split, LabelSplit::segments);
  EXPECT_EQ(options.gap_policy, LabelGapPolicy::keep);
  EXPECT_EQ(to_string(options.split), "segments");
  EXPECT_EQ(to_string(options.gap_policy), "keep");
  Manifest unknown = Manifest::parse("[label]\nsplit = \"random\"\n", "m.toml");
  try {
    LabelOptions::from_manifest(unknown.section("label"));
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(),
                 "m.toml: label.split (line 2): \"random\" is not one of \"counts\", \"fractions\", "
                 "\"segments\", \"sources\"");
  }
}

TEST(LabelOptions, ValidateNamesTheManifestKeyInOneForm) {
  LabelOptions options;
  options.train_fraction = 0.5;
  options.validation_fraction = 0.75;
  try {
    options.validate("m.toml");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(),
                 "m.toml: label.validation_fraction: train_fraction + validation_fraction = 1.25 exceeds 1");
  }
  Manifest manifest =
      Manifest::parse("[label]\ntrain_fraction = 0.5\nvalidation_fraction = 0.75\n", "m.toml");
  try {
    LabelOptions::from_manifest(manifest.section("label"));
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_STREQ(
        error.what(),
        "m.toml: label.validation_fraction (line 3): train_fraction + validation_fraction = 1.25 exceeds 1");
  }
  options = LabelOptions{};
  options.features.clear();
  EXPECT_THROW(options.validate("m.toml"), ConfigError);
}

// tests/data/transfer-tiny.toml end to end through synth, ingest, align and label: each car's
// segments land whole in its split, and the test car's fixes are the quantised phone-urban ones.
TEST(MakeLabels, TinyTransferManifestPutsEachCarIntoItsSplit) {
  const Manifest manifest =
      Manifest::load(std::filesystem::path(GNSSGUARD_SOURCE_DIR) / "tests/data/transfer-tiny.toml");
  ManifestSection synth_section = manifest.section("synth");
  synth::SynthOptions synth_options = synth::SynthOptions::from_manifest(synth_section);
  testing::ScratchDir scratch("label_transfer_tiny");
  synth_options.output_dir = scratch / "tree";
  synth::write_synthetic_tree(synth_options);
  std::vector<AlignedSegment> segments;
  AlignedSegmentSummary summary;
  for (const auto& dir : find_segments(scratch / "tree"))
    segments.push_back(align_segment(read_segment(dir), AlignOptions{}, summary));
  ASSERT_EQ(segments.size(), 6u);
  const LabelSet labels =
      make_labels(segments, LabelOptions::from_manifest(manifest.section("label")), "transfer-tiny.toml");
  const std::vector<std::int64_t> split_of_segment = {kSplitTrain, kSplitTrain, kSplitValidation,
                                                      kSplitTest,  kSplitTest,  kSplitTest};
  for (Eigen::Index i = 0; i < labels.size(); ++i)
    ASSERT_EQ(labels.split[i], split_of_segment[labels.segment[i]]) << i;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const double micro = segments[k].lat_deg[5] * 1e6;
    EXPECT_EQ(std::abs(micro - std::round(micro)) < 1e-6, split_of_segment[k] == kSplitTest)
        << segments[k].source;
  }
}

TEST(MakeLabels, DtCanBeAFeature) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  LabelOptions options;
  options.features = {"can_speed_mps", "dt_s"};
  options.gap_policy = LabelGapPolicy::keep;
  const LabelSet labels = make_labels(real_aligned(), options, "m.toml");
  EXPECT_NEAR(labels.features.col(1).maxCoeff(), 0.2, 1e-6);
}

}  // namespace
}  // namespace gnssguard
