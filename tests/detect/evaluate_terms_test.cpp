// detect takes gamma's prediction-error term from the validation split only: an evaluate.h5
// without it is an error naming the file and dataset, never a silent fallback to test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "schema/evaluate_file.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

SplitEvaluationRecord split_with_max(const std::string& name, double max_m) {
  SplitEvaluationRecord split;
  split.name = name;
  split.sample_index = {0, 1};
  split.target_step_m = Eigen::VectorXd::Ones(2);
  split.predicted_step_m = Eigen::VectorXd::Ones(2);
  split.abs_error_m = Eigen::VectorXd::Zero(2);
  split.metrics.values = Eigen::MatrixXd::Zero(1, 1);
  split.metrics.column_names = {"max_m"};
  split.metrics.row_names = {"lstm"};
  split.histogram_bin_edges_m = (Eigen::VectorXd(2) << 0.0, 1.0).finished();
  split.histogram_counts = Eigen::VectorXd::Constant(1, 2.0);
  split.threshold_terms.values = (Eigen::MatrixXd(1, 6) << max_m, 0.1, 0.2, 0.3, 0.4, 0.5).finished();
  split.threshold_terms.column_names = threshold_term_names();
  return split;
}

std::filesystem::path evaluate_file_with(const testing::ScratchDir& dir,
                                         std::vector<SplitEvaluationRecord> splits) {
  EvaluateResult result;
  result.splits = std::move(splits);
  result.primary_split = "test";
  write_evaluate_file(dir / "evaluate.h5", result, Provenance{});
  return dir / "evaluate.h5";
}

TEST(EvaluateThresholdTerms, ComeFromTheValidationSplit) {
  const testing::ScratchDir dir("terms-validation");
  const auto path =
      evaluate_file_with(dir, {split_with_max("validation", 0.04), split_with_max("test", 0.09)});
  EXPECT_EQ(read_evaluate_threshold_terms(path).term_m("max"), 0.04);
}

TEST(EvaluateThresholdTerms, NoValidationSplitIsAnErrorNamingTheFileAndDatasetNotTheTestTerms) {
  const testing::ScratchDir dir("terms-test-only");
  const auto path = evaluate_file_with(dir, {split_with_max("test", 0.09)});
  try {
    read_evaluate_threshold_terms(path);
    FAIL() << "expected a DataError, not the test split's terms";
  } catch (const DataError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr(path.string()));
    EXPECT_THAT(error.what(), ::testing::HasSubstr("/threshold_terms/validation"));
  }
}

}  // namespace
}  // namespace gnssguard
