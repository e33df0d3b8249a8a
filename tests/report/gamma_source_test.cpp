// The report's gamma without detect.h5 is the paper's 1.5 m + the *validation* maximum, the split
// detect sets it on, whatever split the table shows; without validation terms it is an error
// naming evaluate.h5 and the dataset, never the test maximum.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "report/report_tables.hpp"

namespace gnssguard::report {
namespace {

NamedTable one_lstm_value(const std::string& column, double value) {
  NamedTable table;
  table.values = Eigen::MatrixXd::Constant(1, 1, value);
  table.column_names = {column};
  table.row_names = {"lstm"};
  return table;
}

ReportData evaluate_only(bool with_validation_terms) {
  ReportData data;
  data.inputs.push_back(
      {"evaluate", "evaluate", "evaluate.h5", "/runs/example/evaluate.h5", true, true, std::nullopt});
  EvaluateData evaluate;
  evaluate.primary_split = "test";
  evaluate.metrics["test"] = one_lstm_value("max_m", 0.3);  // the shown split's maximum
  evaluate.threshold_terms["test"] = one_lstm_value("max", 0.3);
  if (with_validation_terms) evaluate.threshold_terms["validation"] = one_lstm_value("max", 0.1);
  data.evaluate = evaluate;
  return data;
}

std::vector<std::string> gamma_row(const Table& table) {
  for (const auto& row : table.rows) {
    if (row.front().rfind("gamma", 0) == 0) return row;
  }
  return {};
}

TEST(PaperComparisonGamma, WithoutDetectItIsTheValidationMaximumNotTheShownSplits) {
  const std::vector<std::string> row = gamma_row(paper_comparison_table(evaluate_only(true), "paper"));
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[2], "1.6");  // 1.5 + 0.1 (validation), not 1.8 (test)
}

TEST(PaperComparisonGamma, WithoutValidationTermsItIsAnErrorNamingTheFileAndDataset) {
  try {
    paper_comparison_table(evaluate_only(false), "paper");
    FAIL() << "expected a DataError, not gamma from the test split";
  } catch (const DataError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("/runs/example/evaluate.h5"));
    EXPECT_THAT(error.what(), ::testing::HasSubstr("/threshold_terms/validation"));
  }
}

}  // namespace
}  // namespace gnssguard::report
