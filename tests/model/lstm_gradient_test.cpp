// Analytic LSTM gradients (BPTT) against central finite differences in double, for every
// parameter, one and several time steps, one and two layers, and each loss.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/random_numbers.hpp"
#include "model/lstm_model.hpp"
#include "model/lstm_network.hpp"

namespace gnssguard {
namespace {

struct GradientCase {
  std::vector<int> hidden_units;
  int window;
  LossKind loss;
  Initialization init;
};

/// e.g. "layers2_window3_mae_keras": the test's name, and how gtest shows the case.
std::string case_name(const GradientCase& c) {
  return "layers" + std::to_string(c.hidden_units.size()) + "_window" + std::to_string(c.window) + "_" +
         to_string(c.loss) + (c.init == Initialization::kKeras ? "_keras" : "_pytorch");
}
void PrintTo(const GradientCase& c, std::ostream* out) { *out << case_name(c); }

Eigen::MatrixXd random_samples(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  Eigen::MatrixXd samples(rows, cols);
  for (Eigen::Index c = 0; c < cols; ++c) {
    for (Eigen::Index r = 0; r < rows; ++r) samples(r, c) = uniform_between(engine, 0.0, 1.0);
  }
  return samples;
}

class LstmGradient : public ::testing::TestWithParam<GradientCase> {};

TEST_P(LstmGradient, MatchesCentralFiniteDifferencesForEveryParameter) {
  const GradientCase& param = GetParam();
  LstmConfig config;
  config.input_features = 3;
  config.hidden_units = param.hidden_units;
  config.window = param.window;
  config.init = param.init;
  LstmModelDouble model = initialise_lstm<double>(config, 7);
  // Non-zero biases everywhere so no gradient term hides behind a zero.
  std::mt19937_64 engine(11);
  for (Eigen::Index k = 0; k < model.parameters.size(); ++k)
    model.parameters[k] += uniform_between(engine, -0.1, 0.1);

  const Eigen::Index batch = 5;
  const Eigen::MatrixXd samples = random_samples(3 * param.window, batch, 3);
  // Targets far from the predictions keep MAE and Huber away from their kinks.
  Eigen::VectorXd targets(batch);
  targets << 2.0, -1.5, 1.8, -2.2, 2.5;
  Loss loss;
  loss.kind = param.loss;
  loss.huber_delta = 1.0;

  Eigen::VectorXd gradient;
  lstm_loss_and_gradient(model, samples, targets, loss, gradient);
  ASSERT_EQ(gradient.size(), model.parameters.size());

  const double step = 1e-6;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < model.parameters.size(); ++k) {
    LstmModelDouble plus = model;
    LstmModelDouble minus = model;
    plus.parameters[k] += step;
    minus.parameters[k] -= step;
    Eigen::VectorXd unused;
    const double numeric = (lstm_loss_and_gradient(plus, samples, targets, loss, unused) -
                            lstm_loss_and_gradient(minus, samples, targets, loss, unused)) /
                           (2.0 * step);
    const double error = std::abs(numeric - gradient[k]) / std::max(1.0, std::abs(numeric));
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-6) << "parameter " << k << ": analytic " << gradient[k] << ", numeric " << numeric;
  }
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Architectures, LstmGradient,
    ::testing::Values(GradientCase{{4}, 1, LossKind::kMae, Initialization::kKeras},
                      GradientCase{{4}, 1, LossKind::kMse, Initialization::kKeras},
                      GradientCase{{4}, 1, LossKind::kHuber, Initialization::kPyTorch},
                      GradientCase{{4}, 4, LossKind::kMae, Initialization::kPyTorch},
                      GradientCase{{4}, 4, LossKind::kMse, Initialization::kKeras},
                      GradientCase{{4}, 4, LossKind::kHuber, Initialization::kKeras},
                      GradientCase{{5, 3}, 3, LossKind::kMae, Initialization::kKeras},
                      GradientCase{{5, 3}, 3, LossKind::kMse, Initialization::kPyTorch},
                      GradientCase{{5, 3}, 3, LossKind::kHuber, Initialization::kKeras},
                      GradientCase{{3, 4, 2}, 2, LossKind::kMse, Initialization::kPyTorch}),
    [](const ::testing::TestParamInfo<GradientCase>& case_info) { return case_name(case_info.param); });

TEST(LstmGradient, HuberUsesBothBranchesCorrectly) {
  // Residuals straddling delta: the quadratic and linear branches each get their own derivative.
  Loss loss{LossKind::kHuber, 0.5};
  Eigen::VectorXd predictions(3), targets(3), gradient;
  predictions << 0.2, 1.0, -2.0;
  targets << 0.0, 0.0, 0.0;
  const double value = loss_value_and_gradient<double>(loss, predictions, targets, gradient);
  EXPECT_NEAR(value, (0.5 * 0.04 + 0.5 * (1.0 - 0.25) + 0.5 * (2.0 - 0.25)) / 3.0, 1e-15);
  EXPECT_NEAR(gradient[0], 0.2 / 3.0, 1e-15);
  EXPECT_NEAR(gradient[1], 0.5 / 3.0, 1e-15);
  EXPECT_NEAR(gradient[2], -0.5 / 3.0, 1e-15);
}

}  // namespace
}  // namespace gnssguard
