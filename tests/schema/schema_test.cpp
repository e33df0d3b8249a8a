// Each file's writer against its reader: a value written and read back is the same value; a
// missing named column is a DataError naming the file and dataset; and the dataset paths the
// schemas use are the ones docs/hdf5-schema.md describes.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "detection/evaluation/score_by_speed.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "model/lstm_predictor.hpp"
#include "schema/align_file.hpp"
#include "schema/attacks_file.hpp"
#include "schema/detect_file.hpp"
#include "schema/evaluate_file.hpp"
#include "schema/ingest_file.hpp"
#include "schema/label_file.hpp"
#include "schema/model_file.hpp"
#include "schema/named_matrix.hpp"
#include "schema/report_file.hpp"
#include "schema/sweep_file.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Eigen's == is false for NaN; the files keep NaN, so compare NaN as equal.
template <typename Matrix>
bool same_values(const Matrix& a, const Matrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const bool both_nan = std::isnan(a(r, c)) && std::isnan(b(r, c));
      if (!both_nan && a(r, c) != b(r, c)) return false;
    }
  }
  return true;
}

NamedMatrix named(Eigen::MatrixXd values, std::vector<std::string> columns,
                  std::vector<std::string> rows = {}) {
  NamedMatrix matrix;
  matrix.values = std::move(values);
  matrix.column_names = std::move(columns);
  matrix.row_names = std::move(rows);
  return matrix;
}

TEST(NamedMatrix, FindsAColumnByName) {
  const NamedMatrix table =
      named((Eigen::MatrixXd(2, 2) << 1, 2, 3, 4).finished(), {"a_m", "b_m"}, {"x", "y"});
  EXPECT_EQ(table.column_index("b_m"), 1);
  EXPECT_EQ(table.column("b_m"), (Eigen::VectorXd(2) << 2, 4).finished());
  EXPECT_EQ(table.find("y", "a_m"), 3.0);
  EXPECT_FALSE(table.find("z", "a_m"));
  EXPECT_FALSE(table.find_column("c_m"));
}

TEST(NamedMatrix, AMissingColumnIsADataErrorNamingTheFileAndDataset) {
  const testing::ScratchDir dir("schema-named-matrix");
  {
    Hdf5Writer writer(dir / "table.h5");
    writer.write("/results/table", Eigen::MatrixXd(Eigen::MatrixXd::Zero(2, 2)),
                 {"1", {"detected", "offset_m"}, ""});
    writer.commit();
  }
  const NamedMatrix table = read_named_matrix(Hdf5Reader(dir / "table.h5"), "/results/table");
  try {
    table.column("time_to_detect_s");
    FAIL() << "no DataError";
  } catch (const DataError& error) {
    EXPECT_EQ(error.file(), (dir / "table.h5").string());
    EXPECT_EQ(error.dataset(), "/results/table");
    EXPECT_NE(error.reason().find("time_to_detect_s"), std::string::npos);
  }
}

TEST(ModelFile, WhatIsWrittenIsReadBack) {
  const testing::ScratchDir dir("schema-model");
  TrainedModel model;
  model.model.config.input_features = 2;
  model.model.config.hidden_units = {3, 2};
  model.model.config.window = 2;
  model.model = initialise_lstm<float>(model.model.config, 5);
  model.feature_names = {"can_speed_mps", "steering_deg"};
  model.normalization_min = (Eigen::VectorXd(2) << 0.0, -30.0).finished();
  model.normalization_max = (Eigen::VectorXd(2) << 30.0, 30.0).finished();
  model.training.epochs = 4;
  model.training.seed = 11;
  model.training.keep_best = false;
  model.train_loss = {1.0, 0.5, 0.25, 0.2};
  model.validation_loss = {1.1, 0.6, 0.3, 0.35};
  model.best_epoch = 3;
  model.stopped_early = true;
  model.seconds = 1.5;
  write_model_file(dir / "model.h5", model, Provenance{});
  const TrainedModel read = read_model_file(dir / "model.h5");
  EXPECT_EQ(read.model.config.hidden_units, model.model.config.hidden_units);
  EXPECT_EQ(read.model.config.window, 2);
  EXPECT_TRUE(read.model.parameters == model.model.parameters);
  EXPECT_EQ(read.feature_names, model.feature_names);
  EXPECT_EQ(read.normalization_min, model.normalization_min);
  EXPECT_EQ(read.normalization_max, model.normalization_max);
  EXPECT_EQ(read.training.epochs, 4);
  EXPECT_EQ(read.training.seed, 11u);
  EXPECT_FALSE(read.training.keep_best);
  EXPECT_EQ(read.train_loss, model.train_loss);
  EXPECT_EQ(read.validation_loss, model.validation_loss);
  EXPECT_EQ(read.best_epoch, 3);
  EXPECT_TRUE(read.stopped_early);
  EXPECT_EQ(read.seconds, 1.5);
}

SensorStream stream(std::vector<std::string> columns, double first_s) {
  SensorStream result;
  result.t_boot_s = (Eigen::VectorXd(3) << first_s, first_s + 0.1, first_s + 0.2).finished();
  result.value = Eigen::MatrixXd::Constant(3, static_cast<Eigen::Index>(columns.size()), first_s);
  result.columns = std::move(columns);
  return result;
}

TEST(IngestFile, WhatIsWrittenIsReadBackSegmentBySegment) {
  const testing::ScratchDir dir("schema-ingest");
  SegmentStreams streams;
  streams.source = "route/3";
  streams.gnss_ublox = stream(gnss_ublox_columns(), 1.0);
  streams.can_speed = stream({"speed_mps"}, 2.0);
  streams.can_steering = stream({"steering_deg"}, 3.0);
  streams.accelerometer = stream({"accel_forward_mps2", "accel_right_mps2", "accel_down_mps2"}, 4.0);
  streams.gyro = stream({"gyro_forward_radps", "gyro_right_radps", "gyro_down_radps"}, 5.0);
  IngestFileWriter writer(dir / "ingest.h5");
  writer.write_segment(0, streams);
  writer.finish({1, 1, {}}, Provenance{});
  IngestFileReader reader(dir / "ingest.h5");
  ASSERT_EQ(reader.segment_names(), std::vector<std::string>{"0"});
  const SegmentStreams read = reader.read_segment("0");
  EXPECT_EQ(read.source, "route/3");
  EXPECT_EQ(read.gnss_ublox.value, streams.gnss_ublox.value);
  EXPECT_EQ(read.accelerometer.columns, streams.accelerometer.columns);
  ASSERT_TRUE(read.gyro.has_value());
  EXPECT_EQ(read.gyro->t_boot_s, streams.gyro->t_boot_s);
  EXPECT_FALSE(read.wheel_speed.has_value());
  EXPECT_FALSE(read.global_pose.has_value());
}

TEST(AlignFile, WhatIsWrittenIsReadBackUnderTheSegmentNamesGiven) {
  const testing::ScratchDir dir("schema-align");
  AlignedSegment segment;
  segment.source = "route/7";
  const Eigen::VectorXd ramp = (Eigen::VectorXd(2) << 1.0, 2.0).finished();
  for (Eigen::VectorXd* column :
       {&segment.t_boot_s, &segment.t_utc_s, &segment.lat_deg, &segment.lon_deg, &segment.gnss_speed_mps,
        &segment.bearing_deg, &segment.can_speed_mps, &segment.steering_deg, &segment.accel_forward_mps2,
        &segment.accel_right_mps2, &segment.accel_down_mps2}) {
    *column = ramp;
  }
  segment.dt_s = (Eigen::VectorXd(2) << 1.0, kNaN).finished();
  segment.gap = {1, 0};
  AlignFileWriter writer(dir / "align.h5");
  writer.write_segment("12", segment, {2, 0, 1});
  AlignFileSummary summary;
  summary.segments = 1;
  summary.gaps = 1;
  writer.finish(summary, Provenance{});
  AlignFileReader reader(dir / "align.h5");
  ASSERT_EQ(reader.segment_names(), std::vector<std::string>{"12"});
  EXPECT_EQ(reader.summary_gaps(), 1u);
  const AlignedSegment read = reader.read_segment("12");
  EXPECT_EQ(read.source, "route/7");
  EXPECT_TRUE(same_values(read.dt_s, segment.dt_s));
  EXPECT_EQ(read.lat_deg, segment.lat_deg);
  EXPECT_EQ(read.gap, segment.gap);
  EXPECT_FALSE(read.has_gyro());
  // Written without wheel speeds, as every align.h5 before them was: it reads with them empty.
  EXPECT_FALSE(read.has_rear_wheel_speeds());
  EXPECT_EQ(read.wheel_speed_rear_left_mps.size(), 0);
  EXPECT_EQ(read_aligned_file(dir / "align.h5").size(), 1u);
}

TEST(AlignFile, RearWheelSpeedsAreWrittenAndReadBackWhenTheSegmentHasThem) {
  const testing::ScratchDir dir("schema-align-wheels");
  AlignedSegment segment;
  segment.source = "route/8";
  const Eigen::VectorXd ramp = (Eigen::VectorXd(2) << 1.0, 2.0).finished();
  for (Eigen::VectorXd* column :
       {&segment.t_boot_s, &segment.t_utc_s, &segment.dt_s, &segment.lat_deg, &segment.lon_deg,
        &segment.gnss_speed_mps, &segment.bearing_deg, &segment.can_speed_mps, &segment.steering_deg,
        &segment.accel_forward_mps2, &segment.accel_right_mps2, &segment.accel_down_mps2}) {
    *column = ramp;
  }
  segment.gap = {0, 0};
  segment.wheel_speed_rear_left_mps = (Eigen::VectorXd(2) << 8.0125, 8.03).finished();
  segment.wheel_speed_rear_right_mps = (Eigen::VectorXd(2) << 7.95, 7.9725).finished();
  {
    AlignFileWriter writer(dir / "align.h5");
    writer.write_segment("0", segment, {2, 0, 0});
    writer.finish(AlignFileSummary{}, Provenance{});
  }
  const std::vector<std::string> paths = testing::dataset_paths(dir / "align.h5");
  EXPECT_NE(std::find(paths.begin(), paths.end(), "/segments/0/wheel_speed_rear_left_mps"), paths.end());
  const AlignedSegment read = AlignFileReader(dir / "align.h5").read_segment("0");
  ASSERT_TRUE(read.has_rear_wheel_speeds());
  EXPECT_EQ(read.wheel_speed_rear_left_mps, segment.wheel_speed_rear_left_mps);
  EXPECT_EQ(read.wheel_speed_rear_right_mps, segment.wheel_speed_rear_right_mps);
}

TEST(LabelFile, WhatIsWrittenIsReadBackWithTheSettingsItRecords) {
  const testing::ScratchDir dir("schema-label");
  LabelSet labels;
  labels.feature_names = {"can_speed_mps"};
  labels.features = (Eigen::MatrixXd(2, 1) << 10.0, 20.0).finished();
  labels.target_step_m = labels.dt_s = labels.can_speed_mps = labels.gnss_speed_mps =
      (Eigen::VectorXd(2) << 1.0, 2.0).finished();
  labels.segment = {0, 0};
  labels.fix_index = {0, 1};
  labels.split = {kSplitTrain, kSplitTest};
  labels.gap = {0, 1};
  labels.normalization_min = Eigen::VectorXd::Constant(1, 10.0);
  labels.normalization_max = Eigen::VectorXd::Constant(1, 20.0);
  labels.gap_steps_dropped = 3;
  write_label_file(dir / "label.h5", labels, {"segments", "keep", 6371000.0}, Provenance{});
  const LabelSet read = read_label_file(dir / "label.h5");
  EXPECT_EQ(read.features, labels.features);
  EXPECT_EQ(read.split, labels.split);
  EXPECT_EQ(read.gap, labels.gap);
  EXPECT_EQ(read.gap_steps_dropped, 3u);
  EXPECT_EQ(read.count(kSplitTest), 1u);
  const LabelSettingsRecord settings = read_label_settings(dir / "label.h5");
  EXPECT_EQ(settings.split, "segments");
  EXPECT_EQ(settings.gap_policy, "keep");
  EXPECT_EQ(settings.earth_radius_m, 6371000.0);
}

// Before issue 12 a Keras model stored PyTorch's two bias vectors per layer (b_ih, b_hh): such a
// model.h5 still reads, its biases folded into Keras's one (b_ih + b_hh), predicting the same.
TEST(ModelFile, AnOlderTwoBiasKerasModelReadsWithItsBiasesFoldedIntoOne) {
  const testing::ScratchDir dir("schema-model-two-bias");
  LstmConfig two_bias;
  two_bias.input_features = 2;
  two_bias.hidden_units = {3, 2};
  two_bias.window = 2;
  two_bias.init = Initialization::kPyTorch;  // the two-bias layout older files used for every init
  const LstmModel old_network = initialise_lstm<float>(two_bias, 8);
  ASSERT_EQ(old_network.parameters.size(), 143);  // 12*(2+3+2) + 8*(3+2+2) + 3
  TrainedModel model;
  model.model = old_network;
  model.model.config.init = Initialization::kKeras;
  model.feature_names = {"can_speed_mps", "steering_deg"};
  model.normalization_min = Eigen::VectorXd::Zero(2);
  model.normalization_max = Eigen::VectorXd::Ones(2);
  model.train_loss = {1.0};
  model.validation_loss = {1.0};
  write_model_file(dir / "model.h5", model, Provenance{});
  const TrainedModel read = read_model_file(dir / "model.h5");
  EXPECT_EQ(read.model.config.init, Initialization::kKeras);
  ASSERT_EQ(read.model.parameters.size(), 123);  // one bias per gate: 143 - 12 - 8
  const Eigen::MatrixXf inputs =
      (Eigen::MatrixXf(3, 4) << 0.1f, 0.9f, 0.4f, 0.2f, 0.7f, 0.3f, 0.5f, 0.5f, 0.0f, 1.0f, 0.8f, 0.6f)
          .finished();
  const Eigen::VectorXf expected = predict(old_network, inputs);
  const Eigen::VectorXf got = predict(read.model, inputs);
  for (Eigen::Index k = 0; k < expected.size(); ++k) EXPECT_NEAR(got[k], expected[k], 1e-6f) << k;
}

TEST(ModelFile, AParameterCountOfNeitherLayoutIsADataErrorNamingBoth) {
  const testing::ScratchDir dir("schema-model-bad-count");
  TrainedModel model;
  model.model.config.input_features = 2;
  model.model.config.hidden_units = {3, 2};
  model.model.config.window = 2;
  model.model.parameters = Eigen::VectorXf::Zero(100);
  model.feature_names = {"can_speed_mps", "steering_deg"};
  model.normalization_min = Eigen::VectorXd::Zero(2);
  model.normalization_max = Eigen::VectorXd::Ones(2);
  model.train_loss = {1.0};
  model.validation_loss = {1.0};
  write_model_file(dir / "model.h5", model, Provenance{});
  EXPECT_THAT([&] { read_model_file(dir / "model.h5"); },
              ::testing::ThrowsMessage<DataError>(
                  ::testing::StrEq(fmt::format("{}: /model/parameters: expected 123 parameters (keras "
                                               "layout, one bias per gate) or 143 (the two-bias "
                                               "layout of model files written before issue 12), got 100",
                                               (dir / "model.h5").string()))));
}

SplitEvaluationRecord split_record(const std::string& name, double offset) {
  SplitEvaluationRecord split;
  split.name = name;
  split.sample_index = {4, 5, 6};
  split.target_step_m = (Eigen::VectorXd(3) << 1.0, 1.1, 1.2).finished();
  split.predicted_step_m = split.target_step_m.array() + offset;
  split.abs_error_m = (split.predicted_step_m - split.target_step_m).cwiseAbs();
  split.metrics =
      named(Eigen::MatrixXd::Constant(2, 3, offset), {"mae_m", "rmse_m", "max_m"}, {"lstm", "can_speed_dt"});
  split.histogram_bin_edges_m = (Eigen::VectorXd(3) << 0.0, 0.5, 1.0).finished();
  split.histogram_counts = (Eigen::VectorXd(2) << 3.0, 0.0).finished();
  split.threshold_terms =
      named((Eigen::MatrixXd(1, 6) << offset, 0.1, 0.2, 0.3, 0.4, 0.5).finished(), threshold_term_names());
  return split;
}

TEST(EvaluateFile, WhatIsWrittenIsReadBack) {
  const testing::ScratchDir dir("schema-evaluate");
  EvaluateResult result;
  result.splits = {split_record("validation", 0.1), split_record("test", 0.2)};
  SeedSpread spread;
  spread.seeds = {1, 2};
  spread.metrics = named((Eigen::MatrixXd(2, 2) << 0.1, 0.2, 0.3, 0.4).finished(), {"mae_m", "max_m"});
  spread.summary =
      named(Eigen::MatrixXd::Constant(4, 2, 0.25), {"mae_m", "max_m"}, {"mean", "sd", "min", "max"});
  spread.split = "test";
  result.seed_spread = spread;
  result.can_speed_scale = 1.02;
  result.primary_split = "test";
  result.rmse_formula = "sqrt(mean(e^2))";
  result.step_latency_us_median = 3.5;
  write_evaluate_file(dir / "evaluate.h5", result, Provenance{});
  const EvaluateResult read = read_evaluate_file(dir / "evaluate.h5");
  ASSERT_EQ(read.splits.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(read.splits[s].name, result.splits[s].name);
    EXPECT_EQ(read.splits[s].sample_index, result.splits[s].sample_index);
    EXPECT_EQ(read.splits[s].predicted_step_m, result.splits[s].predicted_step_m);
    EXPECT_EQ(read.splits[s].abs_error_m, result.splits[s].abs_error_m);
    EXPECT_EQ(read.splits[s].metrics.values, result.splits[s].metrics.values);
    EXPECT_EQ(read.splits[s].metrics.row_names, result.splits[s].metrics.row_names);
    EXPECT_EQ(read.splits[s].histogram_counts, result.splits[s].histogram_counts);
    EXPECT_EQ(read.splits[s].threshold_terms.values, result.splits[s].threshold_terms.values);
  }
  ASSERT_TRUE(read.seed_spread);
  EXPECT_EQ(read.seed_spread->seeds, spread.seeds);
  EXPECT_EQ(read.seed_spread->metrics.values, spread.metrics.values);
  EXPECT_EQ(read.seed_spread->summary.row_names, spread.summary.row_names);
  EXPECT_EQ(read.can_speed_scale, 1.02);
  EXPECT_EQ(read.primary_split, "test");
  EXPECT_EQ(read.rmse_formula, result.rmse_formula);
  EXPECT_EQ(read.step_latency_us_median, 3.5);
  // detect's gamma term comes from the validation split.
  EXPECT_EQ(read_evaluate_threshold_terms(dir / "evaluate.h5").term_m("max"), 0.1);
}

DetectResult detect_result() {
  DetectResult result;
  result.detectors = {{"paper", 2.5, "gnss_error_m 1.5 + validation max", "m", "paper", std::nullopt},
                      {"cusum", 4.0, "p95 / max*1.2", "m", "CUSUM", 0.3}};
  result.gyro_bias_radps = 0.001;
  result.speed_scale = 1.01;
  result.prediction_error_term_m = 1.0;
  ScenarioRecord attack{"0", "drift", "attacks.h5", false, 0, 0, {}, {}, {}, {}, {}, {}};
  ScenarioRecord trace{"trace_0", "trace:route", "route.kml", true, 1, 2, {}, {}, {}, {}, {}, {}};
  for (ScenarioRecord* scenario : {&attack, &trace}) {
    scenario->predicted_step_m = (Eigen::VectorXd(3) << kNaN, 1.0, 1.1).finished();
    scenario->gnss_step_m = (Eigen::VectorXd(3) << kNaN, 1.2, 5.0).finished();
    scenario->detectors = {{(Eigen::VectorXd(3) << kNaN, 0.2, 3.9).finished(), {0, 0, 1}},
                           {Eigen::VectorXd::Constant(3, 0.5), {0, 0, 0}}};
  }
  trace.spoofed_lat_deg = Eigen::VectorXd::Constant(3, 37.0);
  trace.spoofed_lon_deg = Eigen::VectorXd::Constant(3, -122.0);
  trace.attacked = {0, 0, 1};
  result.scenarios = {attack, trace};
  result.results = named(Eigen::MatrixXd::Constant(4, 5, 1.0), detect_result_columns());
  result.result_scenario = {"drift", "drift", "trace:route", "trace:route"};
  result.result_detector = {"paper", "cusum", "paper", "cusum"};
  result.clean = {{0.5, 1, 2.0, kNaN, {}}, {0.5, 0, 0.0, kNaN, {}}};
  result.clean[0].by_speed = named(Eigen::MatrixXd::Constant(10, 6, 0.25), score_by_speed_columns());
  RocRecord roc{Eigen::VectorXd::LinSpaced(3, 0.0, 1.0), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3),
                Eigen::VectorXd::Ones(3), 0.9};
  result.roc = {roc, std::nullopt};
  EqualFalseAlarmRecord equal;
  equal.clean_hours = 0.5;
  equal.resolution_per_hour = 2.0;
  equal.threshold_source = "clean test fixes";
  equal.targets_per_hour = Eigen::VectorXd::Zero(1);
  equal.summary =
      named(Eigen::MatrixXd::Constant(2, 8, 0.5), equal_false_alarm_summary_columns(), {"paper", "cusum"});
  equal.table = named(Eigen::MatrixXd::Constant(4, 7, kNaN), equal_false_alarm_table_columns(),
                      {"paper", "paper", "cusum", "cusum"});
  equal.table_scenario = {"drift", "trace:route", "drift", "trace:route"};
  result.equal_false_alarm = equal;
  result.step_us_median = {1.5, 2.5};
  return result;
}

TEST(DetectFile, WhatIsWrittenIsReadBack) {
  const testing::ScratchDir dir("schema-detect");
  const DetectResult result = detect_result();
  write_detect_file(dir / "detect.h5", result, Provenance{});
  const DetectResult read = read_detect_file(dir / "detect.h5");
  ASSERT_EQ(read.detectors.size(), 2u);
  for (std::size_t d = 0; d < 2; ++d) {
    EXPECT_EQ(read.detectors[d].id, result.detectors[d].id);
    EXPECT_EQ(read.detectors[d].threshold, result.detectors[d].threshold);
    EXPECT_EQ(read.detectors[d].threshold_rule, result.detectors[d].threshold_rule);
    EXPECT_EQ(read.detectors[d].drift_m, result.detectors[d].drift_m);
    EXPECT_EQ(read.clean[d].alarm_events, result.clean[d].alarm_events);
    EXPECT_EQ(read.clean[d].by_speed.values, result.clean[d].by_speed.values) << "by_speed, detector " << d;
    EXPECT_EQ(read.roc[d].has_value(), result.roc[d].has_value());
    EXPECT_EQ(read.step_us_median[d], result.step_us_median[d]);
  }
  EXPECT_EQ(read.roc[0]->threshold, result.roc[0]->threshold);
  EXPECT_EQ(read.roc[0]->auc, 0.9);
  EXPECT_EQ(read.speed_scale, 1.01);
  ASSERT_EQ(read.scenarios.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const ScenarioRecord& a = read.scenarios[k];
    const ScenarioRecord& b = result.scenarios[k];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.external, b.external);
    EXPECT_EQ(a.segment, b.segment);
    EXPECT_EQ(a.onset_fix, b.onset_fix);
    EXPECT_EQ(a.attacked, b.attacked);
    EXPECT_TRUE(same_values(a.gnss_step_m, b.gnss_step_m));
    EXPECT_TRUE(same_values(a.detectors[0].score, b.detectors[0].score));
    EXPECT_EQ(a.detectors[0].alarm, b.detectors[0].alarm);
  }
  EXPECT_EQ(read.results.values, result.results.values);
  EXPECT_EQ(read.result_scenario, result.result_scenario);
  EXPECT_EQ(read.result_detector, result.result_detector);
  ASSERT_TRUE(read.equal_false_alarm);
  EXPECT_TRUE(same_values(read.equal_false_alarm->table.values, result.equal_false_alarm->table.values));
  EXPECT_EQ(read.equal_false_alarm->table.row_names, result.equal_false_alarm->table.row_names);
  EXPECT_EQ(read.equal_false_alarm->table_scenario, result.equal_false_alarm->table_scenario);
  EXPECT_EQ(read.equal_false_alarm->summary.row_names, result.equal_false_alarm->summary.row_names);
  EXPECT_EQ(read.equal_false_alarm->threshold_source, "clean test fixes");
}

TEST(AttacksFile, WhatIsWrittenIsReadBack) {
  const testing::ScratchDir dir("schema-attacks");
  AttackScenarioRecord scenario;
  scenario.id = "0";
  scenario.name = "drift";
  scenario.type = "drift";
  scenario.segment = 2;
  scenario.onset_s = 20.0;
  scenario.duration_s = 30.0;
  scenario.onset_fix = 1;
  scenario.parameters = "rate_mps = 1.0";
  scenario.seed = 9;
  scenario.t_boot_s = (Eigen::VectorXd(3) << 0.0, 0.1, 0.2).finished();
  scenario.true_lat_deg = scenario.spoofed_lat_deg = Eigen::VectorXd::Constant(3, 37.0);
  scenario.true_lon_deg = scenario.spoofed_lon_deg = Eigen::VectorXd::Constant(3, -122.0);
  scenario.spoofed_lat_deg[2] = 37.001;
  scenario.spoofed_speed_mps = Eigen::VectorXd::Constant(3, 12.0);
  scenario.attacked = {0, 1, 1};
  scenario.offset_m = (Eigen::VectorXd(3) << 0.0, 0.0, 111.0).finished();
  write_attacks_file(dir / "attacks.h5", {{scenario}}, Provenance{});
  const AttacksContent read = read_attacks_file(dir / "attacks.h5");
  ASSERT_EQ(read.scenarios.size(), 1u);
  const AttackScenarioRecord& back = read.scenarios[0];
  EXPECT_EQ(back.id, "0");
  EXPECT_EQ(back.name, "drift");
  EXPECT_EQ(back.type, "drift");
  EXPECT_EQ(back.segment, 2);
  EXPECT_EQ(back.onset_s, 20.0);
  EXPECT_EQ(back.duration_s, 30.0);
  EXPECT_EQ(back.onset_fix, 1);
  EXPECT_EQ(back.parameters, scenario.parameters);
  EXPECT_EQ(back.seed, 9);
  EXPECT_EQ(back.t_boot_s, scenario.t_boot_s);
  EXPECT_EQ(back.spoofed_lat_deg, scenario.spoofed_lat_deg);
  EXPECT_EQ(back.spoofed_speed_mps, scenario.spoofed_speed_mps);
  EXPECT_EQ(back.attacked, scenario.attacked);
  EXPECT_EQ(back.offset_m, scenario.offset_m);
}

TEST(ReportFile, HoldsItsFiguresMissingInputsAndProvenance) {
  testing::ScratchDir dir("schema-report");
  const Provenance provenance = make_provenance("report", "[report]\n", 7, {});
  write_report_file(dir / "report.h5", {{"fig3_steps", "fig4_loss"}, {"train", "detect"}}, provenance);
  const Hdf5Reader reader(dir / "report.h5");
  EXPECT_EQ(reader.integer_attribute(report_file::kSummary, "figures"), 2);
  EXPECT_EQ(reader.string_attribute(report_file::kSummary, "missing_inputs"), "train, detect");
  EXPECT_EQ(reader.read_strings(report_file::kFigureNames),
            (std::vector<std::string>{"fig3_steps", "fig4_loss"}));
  EXPECT_EQ(read_provenance(dir / "report.h5").stage, "report");
}

TEST(SchemaPaths, EveryDatasetPathConstantIsInTheSchemaDocument) {
  std::ifstream file(std::string(GNSSGUARD_SOURCE_DIR) + "/docs/hdf5-schema.md");
  std::stringstream text;
  text << file.rdbuf();
  const std::string doc = text.str();
  using namespace model_file;
  using namespace evaluate_file;
  using namespace detect_file;
  EXPECT_NE(doc.find("## attacks.h5"), std::string::npos);
  for (const char* dataset :
       {attacks_file::kTBootS, attacks_file::kTrueLatDeg, attacks_file::kTrueLonDeg,
        attacks_file::kSpoofedLatDeg, attacks_file::kSpoofedLonDeg, attacks_file::kSpoofedSpeedMps,
        attacks_file::kAttacked, attacks_file::kOffsetM}) {
    EXPECT_NE(doc.find(std::string("`") + dataset + "`"), std::string::npos) << dataset;
  }
  for (const char* path : {kParameters,
                           kFeatureNames,
                           kNormalizationMin,
                           kNormalizationMax,
                           kTrainLoss,
                           kValidationLoss,
                           kSearchValues,
                           kSearchObjective,
                           kSearchSeconds,
                           kSearchFromCache,
                           kPredictions,
                           kMetrics,
                           kHistogram,
                           kThresholdTerms,
                           kSeedSeed,
                           kSeedMetrics,
                           kSeedSummary,
                           kSeedSummaryRows,
                           kDetectors,
                           kScenarios,
                           kResultsTable,
                           kResultsScenario,
                           kResultsDetector,
                           kClean,
                           kRoc,
                           kEqualFar,
                           kEqualFarTargets,
                           kEqualFarSummary,
                           kEqualFarSummaryDetector,
                           kEqualFarTable,
                           kEqualFarScenario,
                           kEqualFarDetector,
                           kLatency,
                           ingest_file::kSegments,
                           ingest_file::kSummary,
                           ingest_file::kSkippedSegments,
                           align_file::kSegments,
                           align_file::kSummary,
                           label_file::kFeatures,
                           label_file::kTargetStepM,
                           label_file::kDtS,
                           label_file::kCanSpeedMps,
                           label_file::kGnssSpeedMps,
                           label_file::kSegment,
                           label_file::kFixIndex,
                           label_file::kSplit,
                           label_file::kGap,
                           label_file::kNormalizationMin,
                           label_file::kNormalizationMax,
                           label_file::kSummary,
                           sweep_file::kRunsId,
                           sweep_file::kRunsStatus,
                           sweep_file::kRunsFailedStage,
                           sweep_file::kAxes,
                           sweep_file::kTable,
                           report_file::kSummary,
                           report_file::kFigureNames}) {
    EXPECT_NE(doc.find(std::string("`") + path), std::string::npos) << path;
  }
}

}  // namespace
}  // namespace gnssguard
