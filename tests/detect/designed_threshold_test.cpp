// Thresholds designed for a false-alarm rate: the peaks-over-threshold design on scores whose tail
// is known, checked on scores it was not set on; the closed forms; and no silent fallback when
// validation is too short to fit a tail.
#include "detection/thresholds/designed_threshold.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/error.hpp"
#include "detection/evaluation/metrics.hpp"
#include "stats/cusum_run_length.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

constexpr double kFixesPerHour = 36000.0;  // 10 Hz

Eigen::VectorXd normal_scores(double hours, unsigned seed) {
  std::mt19937_64 generator(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::VectorXd score(static_cast<Eigen::Index>(hours * kFixesPerHour));
  for (Eigen::Index i = 0; i < score.size(); ++i) score[i] = std::abs(noise(generator));
  return score;
}

DesignInputs validation(const Eigen::VectorXd& score, double rate_per_hour) {
  DesignInputs inputs;
  inputs.false_alarms_per_hour = rate_per_hour;
  inputs.validation_scores = {score};
  inputs.validation_hours = static_cast<double>(score.size()) / kFixesPerHour;
  inputs.fixes_per_hour = kFixesPerHour;
  inputs.tail_base_percentile = 99.0;
  return inputs;
}

TEST(DesignedThreshold, TailDesignHoldsItsRateOnScoresItWasNotSetOn) {
  // |N(0,1)| at 10 Hz: 5 validation hours, rate 20 per hour; the exact threshold has
  // 36000 x 2 (1 - Phi(x)) = 20, x = 3.45. Then 20 fresh hours: events within their 95 % Poisson band.
  const double designed =
      design_threshold(ThresholdDesign{}, validation(normal_scores(5.0, 1), 20.0), "half_normal");
  EXPECT_NEAR(designed, normal_upper_quantile(20.0 / kFixesPerHour / 2.0), 0.12);
  const Eigen::VectorXd test = normal_scores(20.0, 2);
  std::vector<std::uint8_t> alarm(static_cast<std::size_t>(test.size()));
  for (Eigen::Index i = 0; i < test.size(); ++i) alarm[static_cast<std::size_t>(i)] = test[i] > designed;
  const double events = static_cast<double>(alarm_event_count(alarm, 0, alarm.size()));
  EXPECT_LT(events / 20.0, poisson_rate_upper_bound(static_cast<std::size_t>(20.0 * 20.0), 20.0));
  EXPECT_GT(events, 20.0 * 20.0 * 0.6);  // not a threshold so high that it hides nothing
}

TEST(DesignedThreshold, ARunAboveTheBaseLevelIsOneCluster) {
  // One long excursion counts once, as one alarm event would: 12 runs of 5 fixes are 12 clusters.
  Eigen::VectorXd score = Eigen::VectorXd::Zero(1200);
  for (int run = 0; run < 12; ++run) score.segment(run * 100, 5).setConstant(1.0 + 0.1 * run);
  DesignInputs inputs = validation(score, 1.0);
  inputs.tail_base_percentile = 90.0;
  const TailFit fit = fit_score_tail(inputs, "runs");
  EXPECT_EQ(fit.cluster_count, 12u);
  EXPECT_NEAR(fit.cluster_rate_per_hour, 12.0 / (1200.0 / kFixesPerHour), 1e-9);
}

TEST(DesignedThreshold, TooFewValidationRunsIsAnErrorNamingTheDetectorAndTheCount) {
  Eigen::VectorXd score = Eigen::VectorXd::Zero(1000);
  for (int run = 0; run < 4; ++run) score[run * 200] = 1.0 + run;
  DesignInputs inputs = validation(score, 1.0);
  try {
    design_threshold(ThresholdDesign{}, inputs, "heading");
    FAIL() << "expected a DataError";
  } catch (const DataError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("heading"));
    EXPECT_THAT(error.what(), ::testing::HasSubstr("4 runs above the base level"));
  }
}

TEST(DesignedThreshold, ChiSquareDesignIsTheQuantileAtThePerFixTail) {
  ThresholdDesign design;
  design.null_model = NullModel::chi_square;
  design.degrees_of_freedom = 20.0;
  DesignInputs inputs;
  inputs.false_alarms_per_hour = 1.0;
  inputs.fixes_per_hour = kFixesPerHour;
  EXPECT_DOUBLE_EQ(design_threshold(design, inputs, "nis"),
                   chi_square_upper_quantile(1.0 / kFixesPerHour, 20.0));
}

TEST(DesignedThreshold, CusumDesignGivesTheRunLengthOfTheRate) {
  ThresholdDesign design;
  design.null_model = NullModel::cusum_arl;
  design.cusum_drift = 0.5;
  DesignInputs inputs;
  inputs.false_alarms_per_hour = 2.0;
  inputs.fixes_per_hour = kFixesPerHour;
  const double h = design_threshold(design, inputs, "innovation_cusum");
  EXPECT_NEAR(cusum_average_run_length(0.5, h), kFixesPerHour / 2.0, 1e-3 * kFixesPerHour);
}

TEST(DesignedThreshold, AClosedFormWithoutItsParameterOrANonPositiveRateIsAConfigError) {
  ThresholdDesign design;
  design.null_model = NullModel::chi_square;
  EXPECT_THROW(design_threshold(design, DesignInputs{}, "nis"), ConfigError);
  design.null_model = NullModel::cusum_arl;
  EXPECT_THROW(design_threshold(design, DesignInputs{}, "cusum"), ConfigError);
  DesignInputs zero_rate;
  zero_rate.false_alarms_per_hour = 0.0;
  EXPECT_THROW(design_threshold(ThresholdDesign{}, zero_rate, "calibrated"), ConfigError);
}

}  // namespace
}  // namespace gnssguard
