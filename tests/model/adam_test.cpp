// Adam (Kingma & Ba 2015, the Keras 2 form): the bias correction of the first steps against
// hand-computed values, and that under the Keras layout one Adam step moves a gate's bias by at
// most the learning rate, as Keras moves its one bias (issue 12, items 7 and 8).
#include "model/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/random_numbers.hpp"
#include "model/loss.hpp"
#include "model/lstm_model.hpp"
#include "model/lstm_network.hpp"

namespace gnssguard {
namespace {

// Textbook Adam with bias-corrected moments m_hat = m / (1 - b1^t), v_hat = v / (1 - b2^t):
// p -= lr m_hat / (sqrt(v_hat) + eps / sqrt(1 - b2^t)), which is the Keras form in adam.hpp.
// Step 1: m_hat = g and v_hat = g^2, so p moves by lr g / (|g| + eps / sqrt(0.001)), almost exactly
// lr whatever |g|: 1 - 0.01 * 0.5 / (0.5 + 3.1623e-6) = 0.99000006325. Without the correction the
// first step would be lr sqrt(1/0.001) * 0.1 = 3.16 lr. Steps 2 and 3 by the same formula.
TEST(Adam, FirstStepsMatchHandComputedBiasCorrectedValues) {
  const AdamOptions options;  // lr 0.01, beta1 0.9, beta2 0.999, epsilon 1e-7
  AdamState<double> state;
  Eigen::VectorXd parameters(2);
  parameters << 1.0, -2.0;
  const double expected[3][2] = {{0.9900000632451532, -1.9900003162177664},
                                 {0.9810143639880274, -1.994942165129777},
                                 {0.9792515836878497, -1.999713489797032}};
  const double gradients[3][2] = {{0.5, -0.1}, {0.2, 0.3}, {-0.4, 0.05}};
  for (int t = 0; t < 3; ++t) {
    const Eigen::VectorXd gradient = (Eigen::VectorXd(2) << gradients[t][0], gradients[t][1]).finished();
    adam_step(options, state, gradient, parameters);
    EXPECT_EQ(state.step, t + 1);
    EXPECT_NEAR(parameters[0], expected[t][0], 1e-15) << "step " << t + 1;
    EXPECT_NEAR(parameters[1], expected[t][1], 1e-15) << "step " << t + 1;
  }
  EXPECT_NEAR(state.first_moment[0], 0.0185, 1e-15);
  EXPECT_NEAR(state.second_moment[1], 0.00010239001, 1e-15);
}

TEST(Adam, ANewParameterSizeRestartsTheMomentsAndTheStepCount) {
  AdamState<double> state;
  Eigen::VectorXd parameters = Eigen::VectorXd::Zero(2);
  adam_step(AdamOptions{}, state, Eigen::VectorXd(Eigen::VectorXd::Ones(2)), parameters);
  adam_step(AdamOptions{}, state, Eigen::VectorXd(Eigen::VectorXd::Ones(2)), parameters);
  Eigen::VectorXd three = Eigen::VectorXd::Zero(3);
  adam_step(AdamOptions{}, state, Eigen::VectorXd(Eigen::VectorXd::Ones(3)), three);
  EXPECT_EQ(state.step, 1);
  EXPECT_NEAR(three[0], -0.01, 1e-7);  // a first step again: lr, bias-corrected
}

// The sum of the bias vectors is what the cell sees (z = ... + b_ih + b_hh).
Eigen::VectorXd gate_biases(const LstmModelDouble& model, const LstmLayerLayout& layer) {
  const Eigen::Index gates = 4 * static_cast<Eigen::Index>(layer.hidden_units);
  Eigen::VectorXd bias = model.parameters.segment(layer.b_ih, gates);
  if (layer.has_recurrent_bias()) bias += model.parameters.segment(layer.b_hh, gates);
  return bias;
}

TEST(Adam, OneStepMovesEachKerasGateBiasByAtMostTheLearningRate) {
  LstmConfig config;
  config.input_features = 2;
  config.hidden_units = {3};
  config.window = 2;
  config.init = Initialization::kKeras;
  LstmModelDouble model = initialise_lstm<double>(config, 4);
  std::mt19937_64 engine(2);
  Eigen::MatrixXd samples(4, 40);  // window 2 x 2 features, one sample per column
  Eigen::VectorXd targets(40);
  for (Eigen::Index k = 0; k < samples.size(); ++k) samples.data()[k] = uniform_01(engine);
  for (Eigen::Index k = 0; k < targets.size(); ++k) targets[k] = 1.0 + uniform_01(engine);
  Eigen::VectorXd gradient;
  lstm_loss_and_gradient(model, samples, targets, Loss{LossKind::kMse}, gradient);
  const LstmLayerLayout layer = lstm_layout(config).layers[0];
  const Eigen::VectorXd before = gate_biases(model, layer);
  AdamState<double> state;
  const AdamOptions options;
  adam_step(options, state, gradient, model.parameters);
  const double largest_move = (gate_biases(model, layer) - before).cwiseAbs().maxCoeff();
  EXPECT_LE(largest_move, options.learning_rate * (1.0 + 1e-9));
  EXPECT_GT(largest_move, 0.5 * options.learning_rate);  // the step did reach the biases
}

}  // namespace
}  // namespace gnssguard
