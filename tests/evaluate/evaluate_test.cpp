// The evaluate stage's seed spread: a seed model.h5 was trained with is read, not trained again,
// and only when that gives the same numbers; an error inside the parallel seed loop reaches the caller.
#include <gtest/gtest.h>

#include "attack/synthetic_drive.hpp"
#include "core/error.hpp"
#include "core/sha256.hpp"
#include "evaluate/evaluate_stage.hpp"
#include "io/route_file.hpp"  // LatLonDeg, which synthetic_drive.hpp uses
#include "predictor/predictor_data.hpp"
#include "predictor/train_stage.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

LabelSet drive_labels() {
  return make_labels({testing::synthetic_drive()}, LabelOptions{}, "evaluate_test.toml");
}

TrainStageOptions small_training(std::uint64_t seed) {
  TrainStageOptions options;
  options.network.hidden_units = {4};
  options.training.epochs = 3;
  options.training.batch_size = 32;
  options.training.seed = seed;
  return options;
}

EvaluateOptions seed_options(std::vector<std::int64_t> seeds) {
  EvaluateOptions options;
  options.seeds = std::move(seeds);
  options.latency_steps = 10;
  return options;
}

Provenance trained_on_provenance(const std::filesystem::path& label_file) {
  Provenance provenance = make_provenance("train", "", 1, {{label_file.string(), sha256_file(label_file)}});
  return provenance;
}

// The premise of reusing model.h5 for its own seed: train and evaluate's retrain use the same
// options and data, so they give the same network bit for bit.
TEST(EvaluateSeeds, RetrainWithTheModelsSeedAndOptionsGivesTheModelsNetwork) {
  const testing::ScratchDir dir("evaluate-seed-retrain");
  const LabelSet labels = drive_labels();
  write_model_file(dir / "model.h5", train_model(labels, small_training(7)), Provenance{});
  const TrainedModel trained = read_model_file(dir / "model.h5");
  LabelSet scaled = labels;  // evaluate applies model.h5's scaling
  scaled.normalization_min = trained.normalization_min;
  scaled.normalization_max = trained.normalization_max;
  const int window = trained.model.config.window;
  const TrainResult retrained = train_lstm(make_split_sequences(scaled, kSplitTrain, window),
                                           make_split_sequences(scaled, kSplitValidation, window),
                                           trained.model.config, trained.training);
  EXPECT_TRUE(retrained.model.parameters == trained.model.parameters);
}

TEST(EvaluateSeeds, ReusingTheModelForItsSeedGivesTheSameSpreadAsRetraining) {
  const testing::ScratchDir dir("evaluate-seed-same");
  const LabelSet labels = drive_labels();
  write_model_file(dir / "model.h5", train_model(labels, small_training(7)), Provenance{});
  const TrainedModel trained = read_model_file(dir / "model.h5");
  const EvaluateResult reused = compute_evaluation(trained, labels, seed_options({7, 8}), true, "label.h5");
  const EvaluateResult retrained =
      compute_evaluation(trained, labels, seed_options({7, 8}), false, "label.h5");
  ASSERT_TRUE(reused.seed_spread && retrained.seed_spread);
  EXPECT_TRUE(reused.seed_spread->metrics.values == retrained.seed_spread->metrics.values);
  EXPECT_TRUE(reused.seed_spread->summary.values == retrained.seed_spread->summary.values);
}

// With a network that no retrain gives (perturbed), the reused seed's row is that network's own
// error: proof the seed was read, not trained; the other seed is still trained.
TEST(EvaluateSeeds, TheModelsSeedIsReadNotTrainedAgain) {
  const testing::ScratchDir dir("evaluate-seed-read");
  const LabelSet labels = drive_labels();
  write_model_file(dir / "model.h5", train_model(labels, small_training(7)), Provenance{});
  TrainedModel perturbed = read_model_file(dir / "model.h5");
  perturbed.model.parameters.array() += 0.05f;
  const EvaluateResult reused = compute_evaluation(perturbed, labels, seed_options({7, 8}), true, "label.h5");
  const EvaluateResult retrained =
      compute_evaluation(perturbed, labels, seed_options({7, 8}), false, "label.h5");
  const double primary_mae_m = *reused.splits.back().metrics.find("lstm", "mae_m");
  const Eigen::Index mae = reused.seed_spread->metrics.column_index("mae_m");
  EXPECT_EQ(reused.seed_spread->metrics.values(0, mae), primary_mae_m);
  EXPECT_NE(retrained.seed_spread->metrics.values(0, mae), primary_mae_m);
  EXPECT_EQ(reused.seed_spread->metrics.values(1, mae), retrained.seed_spread->metrics.values(1, mae));
}

TEST(EvaluateSeeds, AModelIsTrainedOnTheLabelFileItsProvenanceHashes) {
  const testing::ScratchDir dir("evaluate-trained-on");
  const LabelSet labels = drive_labels();
  write_label_file(dir / "label.h5", labels, LabelOptions{}.settings_record(), Provenance{});
  LabelSet other = labels;
  other.target_step_m.array() += 1.0;
  write_label_file(dir / "other.h5", other, LabelOptions{}.settings_record(), Provenance{});
  write_model_file(dir / "model.h5", train_model(labels, small_training(7)),
                   trained_on_provenance(dir / "label.h5"));
  EXPECT_TRUE(model_trained_on(dir / "model.h5", dir / "label.h5"));
  EXPECT_FALSE(model_trained_on(dir / "model.h5", dir / "other.h5"));
}

// Without parallel_for the exception would leave the OpenMP region and terminate the process.
TEST(EvaluateSeeds, AnErrorInsideTheParallelSeedLoopReachesTheCaller) {
  const testing::ScratchDir dir("evaluate-seed-throw");
  const LabelSet labels = drive_labels();
  write_model_file(dir / "model.h5", train_model(labels, small_training(7)), Provenance{});
  TrainedModel trained = read_model_file(dir / "model.h5");
  trained.training.batch_size = 0;  // refused by train_lstm, which only the seed loop calls
  EXPECT_THROW(compute_evaluation(trained, labels, seed_options({1, 2, 3}), false, "label.h5"), ConfigError);
}

}  // namespace
}  // namespace gnssguard
