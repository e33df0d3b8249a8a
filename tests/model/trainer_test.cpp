// Training behaviour: it learns a known smooth function, is bit-reproducible for a seed at any
// thread count, and early stopping / keep_best return what they promise.
#include "model/trainer.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "core/error.hpp"
#include "core/random_numbers.hpp"
#include "model/lstm_predictor.hpp"

namespace gnssguard {
namespace {

// y = 0.5 x0 + sin(3 x1), x2 is a distractor; x in [0, 1]^3.
SequenceSet smooth_function_set(Eigen::Index count, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  SequenceSet set;
  set.window = 1;
  set.features = 3;
  set.inputs.resize(count, 3);
  set.targets.resize(count);
  for (Eigen::Index r = 0; r < count; ++r) {
    for (int k = 0; k < 3; ++k) set.inputs(r, k) = static_cast<float>(uniform_01(engine));
    set.targets[r] = 0.5f * set.inputs(r, 0) + std::sin(3.0f * set.inputs(r, 1));
  }
  return set;
}

LstmConfig small_config() {
  LstmConfig config;
  config.input_features = 3;
  config.hidden_units = {20};
  return config;
}

TEST(TrainLstm, DrivesMseOfSmoothFunctionBelowBound) {
  const SequenceSet train = smooth_function_set(1000, 1);
  const SequenceSet validation = smooth_function_set(300, 2);
  TrainOptions options;
  options.epochs = 60;
  options.loss.kind = LossKind::kMse;
  options.seed = 3;
  const TrainResult result = train_lstm(train, validation, small_config(), options);
  const Eigen::VectorXf predicted = predict(result.model, validation.inputs);
  const double mse = (predicted - validation.targets).squaredNorm() / static_cast<double>(validation.size());
  const double target_variance = (validation.targets.array() - validation.targets.mean()).square().mean();
  EXPECT_LT(mse, 2e-3) << "target variance " << target_variance;
  EXPECT_LT(result.validation_loss.back(), 0.05 * target_variance);
  EXPECT_LT(result.train_loss.back(), result.train_loss.front());
  EXPECT_EQ(result.train_loss.size(), 60u);
}

TEST(TrainLstm, SameSeedGivesIdenticalWeightsAtOneAndTwoThreads) {
  const SequenceSet train = smooth_function_set(400, 4);
  const SequenceSet validation = smooth_function_set(600, 5);
  TrainOptions options;
  options.epochs = 5;
  options.seed = 11;
  LstmConfig config = small_config();
  config.hidden_units = {12, 6};
  config.window = 1;
  omp_set_num_threads(1);
  const TrainResult one = train_lstm(train, validation, config, options);
  omp_set_num_threads(2);
  const TrainResult two = train_lstm(train, validation, config, options);
  const TrainResult again = train_lstm(train, validation, config, options);
  EXPECT_EQ(one.model.parameters, two.model.parameters);
  EXPECT_EQ(two.model.parameters, again.model.parameters);
  EXPECT_EQ(one.validation_loss, two.validation_loss);
  options.seed = 12;
  EXPECT_NE(train_lstm(train, validation, config, options).model.parameters, one.model.parameters);
}

TEST(TrainLstm, KeepBestReturnsTheBestValidationEpochAndPatienceStops) {
  const SequenceSet train = smooth_function_set(200, 6);
  const SequenceSet validation = smooth_function_set(100, 7);
  TrainOptions options;
  options.epochs = 200;
  options.learning_rate = 0.2;  // noisy on purpose, so validation stops improving
  options.patience = 3;
  options.seed = 1;
  std::vector<int> seen;
  const TrainResult result = train_lstm(train, validation, small_config(), options,
                                        [&](const EpochReport& report) { seen.push_back(report.epoch); });
  ASSERT_TRUE(result.stopped_early);
  EXPECT_EQ(result.train_loss.size(), static_cast<std::size_t>(result.best_epoch + options.patience));
  EXPECT_EQ(seen.size(), result.train_loss.size());
  const double best = *std::min_element(result.validation_loss.begin(), result.validation_loss.end());
  EXPECT_EQ(result.validation_loss[result.best_epoch - 1], best);
  const Eigen::VectorXf predicted = predict(result.model, validation.inputs);
  EXPECT_NEAR(loss_value<float>(options.loss, predicted, validation.targets), best, 1e-6);
}

TEST(TrainLstm, RejectsMismatchedDataAndBadOptions) {
  const SequenceSet train = smooth_function_set(10, 1);
  LstmConfig config = small_config();
  config.input_features = 4;
  try {
    train_lstm(train, train, config, TrainOptions{});
    FAIL();
  } catch (const DataError& error) {
    EXPECT_STREQ(error.what(), "train: expected window 1 x 4 features (model), got window 1 x 3 features");
  }
  TrainOptions options;
  options.batch_size = 0;
  try {
    train_lstm(train, train, small_config(), options);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(), "train.batch_size: must be >= 1, got 0");
  }
}

}  // namespace
}  // namespace gnssguard
