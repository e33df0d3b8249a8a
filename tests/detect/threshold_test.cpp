// Tests of threshold rules and their calibration on clean scores.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "detection/thresholds/threshold_rule.hpp"

namespace gnssguard {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Threshold, MaxAndPercentileMatchHandComputedValuesAndSkipNan) {
  Eigen::VectorXd scores(6);
  scores << 0.4, NAN, 0.1, 0.3, 0.2, 0.5;  // finite, sorted: 0.1 0.2 0.3 0.4 0.5
  EXPECT_DOUBLE_EQ(calibrate_threshold(scores, parse_threshold_rule("max")), 0.5);
  EXPECT_DOUBLE_EQ(calibrate_threshold(scores, parse_threshold_rule("percentile:50")), 0.3);
  // position 0.9 * 4 = 3.6 -> 0.4 + 0.6 * 0.1 (numpy's linear interpolation)
  EXPECT_NEAR(calibrate_threshold(scores, parse_threshold_rule("percentile:90")), 0.46, 1e-12);
  EXPECT_NEAR(calibrate_threshold(scores, parse_threshold_rule("max*1.5")), 0.75, 1e-12);
}

TEST(Threshold, BadRulesAreConfigErrorsNamingTheKey) {
  EXPECT_THAT([] { parse_threshold_rule("median", "detect.rule"); },
              ThrowsMessage<ConfigError>(
                  HasSubstr("detect.rule: unknown threshold rule 'median', expected max or percentile:<p>")));
  EXPECT_THAT([] { parse_threshold_rule("percentile:101", "k"); },
              ThrowsMessage<ConfigError>(HasSubstr("k: expected a percentile in [0, 100], got 101")));
  EXPECT_THAT([] { parse_threshold_rule("max*0", "k"); },
              ThrowsMessage<ConfigError>(HasSubstr("expected a margin > 0, got 0")));
  EXPECT_THAT([] { parse_threshold_rule("percentile:x", "k"); },
              ThrowsMessage<ConfigError>(HasSubstr("expected a number for the percentile, got 'x'")));
}

TEST(Threshold, AllNanScoresAreADataError) {
  const Eigen::VectorXd scores = Eigen::VectorXd::Constant(3, NAN);
  EXPECT_THAT([&] { calibrate_threshold(scores, ThresholdRule{}); },
              ThrowsMessage<DataError>(HasSubstr("expected finite scores to calibrate on, got none of 3")));
}

}  // namespace
}  // namespace gnssguard
