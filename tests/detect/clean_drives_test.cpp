// Which residuals belong to which split: a step's residual is stored at the fix that ends it, so
// the residual at a split's first fix is the previous split's last step and must stay out of it.
#include "detection/evaluation/clean_drives.hpp"

#include <gtest/gtest.h>

namespace gnssguard {
namespace {

/// One segment, fixes 0-9 train, 10-19 validation, 20-29 test (label fix f is the step f -> f+1).
LabelSet contiguous_splits() {
  LabelSet labels;
  for (std::int64_t fix = 0; fix < 30; ++fix) {
    labels.segment.push_back(0);
    labels.fix_index.push_back(fix);
    labels.split.push_back(fix / 10);
  }
  labels.target_step_m = Eigen::VectorXd::Ones(30);
  return labels;
}

TEST(SplitRanges, EachSplitStartsAtItsOwnFirstStepsResidual) {
  const auto ranges = split_ranges(contiguous_splits(), 1);
  // Validation's steps are 10->11 .. 19->20: residuals at fixes 11..20. The residual at fix 10 is
  // the training step 9->10 and must not calibrate a threshold.
  EXPECT_EQ(ranges[0][kSplitValidation].begin, 11);
  EXPECT_EQ(ranges[0][kSplitValidation].end, 21);
  // The residual at fix 20 (validation's step 19->20) is not a clean-test false alarm.
  EXPECT_EQ(ranges[0][kSplitTest].begin, 21);
  EXPECT_EQ(ranges[0][kSplitTest].end, 31);
  EXPECT_EQ(ranges[0][kSplitTrain].begin, 1);
}

TEST(SplitRanges, NoResidualBelongsToTwoSplits) {
  const auto ranges = split_ranges(contiguous_splits(), 1);
  EXPECT_LE(ranges[0][kSplitTrain].end, ranges[0][kSplitValidation].begin);
  EXPECT_LE(ranges[0][kSplitValidation].end, ranges[0][kSplitTest].begin);
}

}  // namespace
}  // namespace gnssguard
