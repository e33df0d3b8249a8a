// Error metrics on a hand-computed set, and the baselines' fit, which must see the training split
// only (issue 12, item 8).
#include "evaluate/error_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "evaluate/baselines.hpp"

namespace gnssguard {
namespace {

// Errors predicted - target = 0.1, -0.2, 0.3, -0.4 and one NaN (skipped): |e| = 0.1 .. 0.4.
// MAE = 1.0 / 4 = 0.25; RMSE = sqrt((0.01 + 0.04 + 0.09 + 0.16) / 4) = sqrt(0.075) = 0.27386
// (the paper's printed (1/N) sqrt(sum e^2) would give 0.1369, below the MAE); max 0.4, min 0.1.
// Percentiles (type 7, h = p/100 * 3): p50 h = 1.5 -> 0.25; p90 h = 2.7 -> 0.37; p95 -> 0.385;
// p99 -> 0.397; p99.9 -> 0.3997.
TEST(ErrorMetrics, MatchHandComputedValuesAndSkipNonFinitePairs) {
  const Eigen::VectorXd target = (Eigen::VectorXd(5) << 1.0, 2.0, 3.0, 4.0, 5.0).finished();
  const Eigen::VectorXd predicted = (Eigen::VectorXd(5) << 1.1, 1.8, 3.3, 3.6, NAN).finished();
  const ErrorMetrics metrics = compute_error_metrics(predicted, target);
  EXPECT_NEAR(metrics.mae_m, 0.25, 1e-12);
  EXPECT_NEAR(metrics.rmse_m, std::sqrt(0.075), 1e-12);
  EXPECT_NEAR(metrics.max_m, 0.4, 1e-12);
  EXPECT_NEAR(metrics.min_m, 0.1, 1e-12);
  const std::vector<double> expected = {0.25, 0.37, 0.385, 0.397, 0.3997};
  ASSERT_EQ(metrics.percentiles_m.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(metrics.percentiles_m[k], expected[k], 1e-12) << k;
  const std::vector<double> row = metrics.as_row();
  ASSERT_EQ(row.size(), metric_names().size());
  EXPECT_EQ(row[0], metrics.mae_m);
  EXPECT_EQ(row[1], metrics.rmse_m);
  EXPECT_EQ(row[8], metrics.percentiles_m[4]);
}

TEST(ErrorMetrics, NoFinitePairIsANumericError) {
  const Eigen::VectorXd nan = Eigen::VectorXd::Constant(3, NAN);
  EXPECT_THROW(compute_error_metrics(nan, Eigen::VectorXd::Zero(3)), NumericError);
  EXPECT_THROW(compute_error_metrics(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(3)), std::logic_error);
}

// Eight samples, two features (can speed, steering): rows 0-3 train, 4-5 validation, 6-7 test.
LabelSet small_labels() {
  LabelSet labels;
  labels.feature_names = {"can_speed_mps", "steering_deg"};
  labels.can_speed_mps = (Eigen::VectorXd(8) << 10.0, 12.0, 14.0, 11.0, 13.0, 9.0, 15.0, 10.5).finished();
  labels.dt_s = Eigen::VectorXd::Constant(8, 0.1);
  labels.gnss_speed_mps = labels.can_speed_mps;
  labels.features.resize(8, 2);
  labels.features.col(0) = labels.can_speed_mps;
  labels.features.col(1) << 1.0, -2.0, 0.5, 3.0, -1.0, 2.0, 0.0, 1.5;
  labels.target_step_m = (Eigen::VectorXd(8) << 1.02, 1.21, 1.43, 1.12, 1.30, 0.95, 1.50, 1.07).finished();
  labels.split = {kSplitTrain,      kSplitTrain,      kSplitTrain, kSplitTrain,
                  kSplitValidation, kSplitValidation, kSplitTest,  kSplitTest};
  labels.segment.assign(8, 0);
  labels.fix_index = {0, 1, 2, 3, 4, 5, 6, 7};
  labels.gap.assign(8, 0);
  return labels;
}

TEST(Baselines, CanSpeedScaleIsTheLeastSquaresScaleOverTheTrainingRows) {
  const LabelSet labels = small_labels();
  // x = CAN speed x dt = 1.0, 1.2, 1.4, 1.1 against 1.02, 1.21, 1.43, 1.12:
  // sum xy = 1.02 + 1.452 + 2.002 + 1.232 = 5.706, sum xx = 1 + 1.44 + 1.96 + 1.21 = 5.61.
  EXPECT_NEAR(fit_baselines(labels).can_speed_scale, 5.706 / 5.61, 1e-12);
}

TEST(Baselines, FitIsUnchangedWhenOnlyValidationAndTestDataChange) {
  const LabelSet labels = small_labels();
  LabelSet changed = labels;
  for (Eigen::Index i = 4; i < 8; ++i) {
    changed.target_step_m[i] *= 3.0;
    changed.can_speed_mps[i] += 7.0;
    changed.features.row(i) *= -2.0;
  }
  const BaselineModels before = fit_baselines(labels);
  const BaselineModels after = fit_baselines(changed);
  EXPECT_EQ(after.can_speed_scale, before.can_speed_scale);
  EXPECT_EQ(after.linear_coefficients, before.linear_coefficients);
  LabelSet train_changed = labels;
  train_changed.target_step_m[0] += 0.1;  // and the fit does see the training rows
  EXPECT_NE(fit_baselines(train_changed).can_speed_scale, before.can_speed_scale);
}

TEST(Baselines, NoTrainingRowIsADataError) {
  LabelSet labels = small_labels();
  labels.split.assign(8, kSplitTest);
  EXPECT_THROW(fit_baselines(labels), DataError);
}

}  // namespace
}  // namespace gnssguard
