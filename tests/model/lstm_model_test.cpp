// Initialisation statistics, parameter layout, a hand-computed forward pass and inference paths.
#include "model/lstm_model.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "core/random_numbers.hpp"
#include "model/lstm_network.hpp"
#include "model/lstm_predictor.hpp"
#include "model/sequence_set.hpp"

// Counting malloc (glibc interposition): Eigen and operator new both allocate through malloc,
// so this lets a test prove the single-sample path never touches the heap.
namespace {
std::atomic<long> g_allocations{0};
}
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}

namespace gnssguard {
namespace {

LstmConfig paper_config(Initialization init = Initialization::kKeras) {
  LstmConfig config;
  config.input_features = 3;
  config.hidden_units = {50};
  config.window = 1;
  config.init = init;
  return config;
}

TEST(LstmLayout, MatchesPyTorchStateDictOrderAndSizes) {
  LstmConfig config = paper_config(Initialization::kPyTorch);
  config.hidden_units = {50, 20};
  const LstmLayout layout = lstm_layout(config);
  ASSERT_EQ(layout.layers.size(), 2u);
  EXPECT_EQ(layout.layers[0].w_ih, 0);
  EXPECT_EQ(layout.layers[0].w_hh, 200 * 3);
  EXPECT_EQ(layout.layers[0].b_ih, 200 * 3 + 200 * 50);
  EXPECT_EQ(layout.layers[0].b_hh, layout.layers[0].b_ih + 200);
  EXPECT_EQ(layout.layers[1].w_ih, layout.layers[0].b_hh + 200);
  EXPECT_EQ(layout.layers[1].input_size, 50);
  EXPECT_EQ(layout.w_out, layout.layers[1].b_hh + 80);
  EXPECT_EQ(layout.parameter_count, layout.w_out + 20 + 1);
  // Paper network: 4*50*(3+50) + 2*200 + 50 + 1 (PyTorch counts both bias vectors).
  EXPECT_EQ(lstm_layout(paper_config(Initialization::kPyTorch)).parameter_count, 10600 + 400 + 51);
}

// Keras has one bias per gate: two identical copies would get identical gradients, so Adam would
// move their sum twice as far per step as Keras moves its one bias.
TEST(LstmLayout, KerasLayoutHasOneBiasPerGate) {
  LstmConfig config = paper_config(Initialization::kKeras);
  config.hidden_units = {50, 20};
  const LstmLayout layout = lstm_layout(config);
  EXPECT_EQ(layout.layers[0].b_ih, 200 * 3 + 200 * 50);
  EXPECT_FALSE(layout.layers[0].has_recurrent_bias());
  EXPECT_EQ(layout.layers[1].w_ih, layout.layers[0].b_ih + 200);
  EXPECT_EQ(layout.w_out, layout.layers[1].b_ih + 80);
  // The paper's net as Keras counts it: lstm 4*50*(3+50+1) = 10800, dense 50 + 1.
  EXPECT_EQ(lstm_layout(paper_config(Initialization::kKeras)).parameter_count, 10851);
}

TEST(LstmConfig, RejectsBadValuesNamingTheKey) {
  LstmConfig config = paper_config();
  config.window = 0;
  try {
    config.validate();
    FAIL() << "window 0 accepted";
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(), "model.window: must be >= 1, got 0");
  }
  config = paper_config();
  config.hidden_units = {50, 0};
  EXPECT_THROW(config.validate(), ConfigError);
}

TEST(KerasInit, ForgetBiasIsOneOtherBiasesZeroAndRecurrentKernelOrthogonal) {
  const LstmModelDouble model = initialise_lstm<double>(paper_config(), 42);
  const LstmLayout layout = lstm_layout(model.config);
  const LstmLayerLayout& layer = layout.layers[0];
  const Eigen::VectorXd b_ih = model.parameters.segment(layer.b_ih, 200);
  EXPECT_EQ(b_ih.segment(50, 50), Eigen::VectorXd::Ones(50));
  EXPECT_EQ(b_ih.head(50), Eigen::VectorXd::Zero(50));
  EXPECT_EQ(b_ih.tail(100), Eigen::VectorXd::Zero(100));
  EXPECT_FALSE(layer.has_recurrent_bias());
  const Eigen::Map<const RowMajorMatrixX<double>> w_hh(model.parameters.data() + layer.w_hh, 200, 50);
  EXPECT_LT((w_hh.transpose() * w_hh - Eigen::MatrixXd::Identity(50, 50)).cwiseAbs().maxCoeff(), 1e-12);
  // Glorot-uniform input kernel: |w| <= sqrt(6/(3+200)) and variance limit^2/3.
  const Eigen::VectorXd w_ih = model.parameters.segment(layer.w_ih, 600);
  const double limit = std::sqrt(6.0 / 203.0);
  EXPECT_LE(w_ih.cwiseAbs().maxCoeff(), limit);
  const double variance = w_ih.squaredNorm() / 600.0;
  EXPECT_NEAR(variance, limit * limit / 3.0, 0.15 * limit * limit / 3.0);
  EXPECT_EQ(model.parameters[layout.b_out], 0.0);
}

TEST(PyTorchInit, EveryLstmWeightAndBiasIsUniformWithinOneOverSqrtH) {
  const LstmModelDouble model = initialise_lstm<double>(paper_config(Initialization::kPyTorch), 42);
  const LstmLayout layout = lstm_layout(model.config);
  const Eigen::VectorXd lstm = model.parameters.head(layout.w_out);
  const double limit = 1.0 / std::sqrt(50.0);
  EXPECT_LE(lstm.cwiseAbs().maxCoeff(), limit);
  EXPECT_NEAR(lstm.mean(), 0.0, 0.01);
  EXPECT_NEAR(lstm.squaredNorm() / static_cast<double>(lstm.size()), limit * limit / 3.0,
              0.05 * limit * limit / 3.0);
  EXPECT_NE(model.parameters.segment(layout.layers[0].b_hh, 200), Eigen::VectorXd::Zero(200));
}

TEST(LstmInit, SameSeedSameWeightsOtherSeedOtherWeights) {
  EXPECT_EQ(initialise_lstm<float>(paper_config(), 5).parameters,
            initialise_lstm<float>(paper_config(), 5).parameters);
  EXPECT_NE(initialise_lstm<float>(paper_config(), 5).parameters,
            initialise_lstm<float>(paper_config(), 6).parameters);
}

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

TEST(LstmForward, MatchesHandComputedCellEquationsOverTwoSteps) {
  LstmConfig config;
  config.input_features = 1;
  config.hidden_units = {1};
  config.window = 2;
  config.init = Initialization::kPyTorch;  // the layout with both bias vectors
  LstmModelDouble model{config, Eigen::VectorXd(lstm_layout(config).parameter_count)};
  // w_ih [i f g o], w_hh [i f g o], b_ih, b_hh, w_out, b_out
  model.parameters << 0.5, -0.3, 0.8, 0.2, 0.1, 0.4, -0.6, 0.3, 0.05, 0.1, -0.2, 0.0, 0.01, 0.02, 0.03, -0.04,
      1.5, 0.25;
  const double x0 = 0.7, x1 = -0.4;
  auto gate = [&](int k, double x, double h) {
    return model.parameters[k] * x + model.parameters[4 + k] * h + model.parameters[8 + k] +
           model.parameters[12 + k];
  };
  double h = 0.0, c = 0.0;
  for (double x : {x0, x1}) {
    const double i = sigmoid(gate(0, x, h)), f = sigmoid(gate(1, x, h));
    const double g = std::tanh(gate(2, x, h)), o = sigmoid(gate(3, x, h));
    c = f * c + i * g;
    h = o * std::tanh(c);
  }
  Eigen::MatrixXd inputs(1, 2);
  inputs << x0, x1;
  EXPECT_NEAR(predict(model, inputs)[0], 1.5 * h + 0.25, 1e-14);
}

TEST(LstmForward, KerasLayoutMatchesHandComputedCellEquationsWithOneBias) {
  LstmConfig config;
  config.input_features = 1;
  config.hidden_units = {1};
  config.window = 2;
  config.init = Initialization::kKeras;
  LstmModelDouble model{config, Eigen::VectorXd(lstm_layout(config).parameter_count)};
  // w_ih [i f g o], w_hh [i f g o], bias [i f g o] (Keras: one per gate), w_out, b_out
  ASSERT_EQ(model.parameters.size(), 14);
  model.parameters << 0.5, -0.3, 0.8, 0.2, 0.1, 0.4, -0.6, 0.3, 0.06, 0.12, -0.17, -0.04, 1.5, 0.25;
  const double x0 = 0.7, x1 = -0.4;
  auto gate = [&](int k, double x, double h) {
    return model.parameters[k] * x + model.parameters[4 + k] * h + model.parameters[8 + k];
  };
  double h = 0.0, c = 0.0;
  for (double x : {x0, x1}) {
    const double i = sigmoid(gate(0, x, h)), f = sigmoid(gate(1, x, h));
    const double g = std::tanh(gate(2, x, h)), o = sigmoid(gate(3, x, h));
    c = f * c + i * g;
    h = o * std::tanh(c);
  }
  Eigen::MatrixXd inputs(1, 2);
  inputs << x0, x1;
  EXPECT_NEAR(predict(model, inputs)[0], 1.5 * h + 0.25, 1e-14);
  LstmStepPredictor predictor(cast_model<float>(model));
  const std::vector<float> window = {0.7f, -0.4f};
  EXPECT_NEAR(predictor.predict(window), 1.5 * h + 0.25, 1e-5);
}

TEST(LstmStepPredictor, AgreesWithBatchPredictionAndNeverAllocates) {
  LstmConfig config = paper_config();
  config.hidden_units = {16, 8};
  config.window = 4;
  const LstmModel model = initialise_lstm<float>(config, 9);
  std::mt19937_64 engine(1);
  Eigen::MatrixXf inputs(300, 12);
  for (Eigen::Index k = 0; k < inputs.size(); ++k) inputs.data()[k] = static_cast<float>(uniform_01(engine));
  const Eigen::VectorXf batch = predict(model, inputs);
  LstmStepPredictor predictor(model);
  std::vector<float> sample(12);
  for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
    for (int k = 0; k < 12; ++k) sample[k] = inputs(r, k);
    const long before = g_allocations.load();
    const float single = predictor.predict(sample);
    EXPECT_EQ(g_allocations.load(), before) << "heap allocation in predict, row " << r;
    ASSERT_NEAR(single, batch[r], 1e-5f) << "row " << r;
  }
  EXPECT_THROW(predictor.predict(std::span<const float>(sample.data(), 11)), std::logic_error);
  const long before_batch = g_allocations.load();
  predict(model, Eigen::MatrixXf(inputs.topRows(2)));
  EXPECT_GT(g_allocations.load(), before_batch) << "the allocation counter does not see Eigen";
}

TEST(LstmPredict, SameResultAtOneAndTwoThreads) {
  const LstmModel model = initialise_lstm<float>(paper_config(), 3);
  Eigen::MatrixXf inputs = Eigen::MatrixXf::Random(1487, 3).cwiseAbs();
  omp_set_num_threads(1);
  const Eigen::VectorXf one = predict(model, inputs);
  omp_set_num_threads(2);
  const Eigen::VectorXf two = predict(model, inputs);
  EXPECT_EQ(one, two);
}

TEST(SequenceSet, WindowsNeverCrossAGroupAndKeepOldestFirst) {
  Eigen::MatrixXf features(6, 2);
  features << 0, 10, 1, 11, 2, 12, 3, 13, 4, 14, 5, 15;
  Eigen::VectorXf targets(6);
  targets << 100, 101, 102, 103, 104, 105;
  std::vector<Eigen::Index> kept;
  const SequenceSet set = make_sequence_set(features, targets, 2, {7, 7, 7, 8, 8, 8}, &kept);
  EXPECT_EQ(kept, (std::vector<Eigen::Index>{1, 2, 4, 5}));
  ASSERT_EQ(set.size(), 4);
  EXPECT_EQ(set.inputs.row(0), (Eigen::RowVector4f() << 0, 10, 1, 11).finished());
  EXPECT_EQ(set.inputs.row(2), (Eigen::RowVector4f() << 3, 13, 4, 14).finished());
  EXPECT_EQ(set.targets[2], 104.0f);
  set.validate("train");
}

TEST(SequenceSet, ValidateNamesTheBadDataset) {
  SequenceSet set;
  set.window = 1;
  set.features = 3;
  set.inputs = Eigen::MatrixXf::Zero(4, 2);
  set.targets = Eigen::VectorXf::Zero(4);
  try {
    set.validate("train");
    FAIL();
  } catch (const DataError& error) {
    EXPECT_STREQ(error.what(), "train.inputs: expected 3 columns (window 1 x 3 features), got 2");
  }
}

}  // namespace
}  // namespace gnssguard
