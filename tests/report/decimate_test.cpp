// Min/max decimation of the report's long series: what is drawn must keep every peak and trough.
#include "report/decimate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "report/report_figures.hpp"

namespace gnssguard::report {
namespace {

TEST(MinMaxRows, ShortSeriesComeBackWhole) {
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(10, 0.0, 9.0);
  const Eigen::VectorX<Eigen::Index> rows = min_max_rows(y, 10);
  ASSERT_EQ(rows.size(), 10);
  for (Eigen::Index i = 0; i < 10; ++i) EXPECT_EQ(rows(i), i);
}

TEST(MinMaxRows, EachRunKeepsItsSmallestAndLargestInOrder) {
  // 12 samples, 4 points: two runs of 6. Run 0 peaks at 2 (9) and dips at 4 (-3); run 1 dips at 7, peaks
  // at 11.
  Eigen::VectorXd y(12);
  y << 0, 1, 9, 2, -3, 0, 5, 4, 6, 6, 7, 8;
  const Eigen::VectorX<Eigen::Index> rows = min_max_rows(y, 4);
  ASSERT_EQ(rows.size(), 4);
  EXPECT_EQ(rows(0), 2);
  EXPECT_EQ(rows(1), 4);
  EXPECT_EQ(rows(2), 7);
  EXPECT_EQ(rows(3), 11);
}

TEST(MinMaxRows, AnAllNanRunKeepsOneNanRowSoTheGapStays) {
  Eigen::VectorXd y(8);
  y << 1, 2, 3, 4, NAN, NAN, NAN, NAN;
  const Eigen::VectorX<Eigen::Index> rows = min_max_rows(y, 4);
  ASSERT_EQ(rows.size(), 3);
  EXPECT_TRUE(std::isnan(y(rows(2))));
}

TEST(MinMaxRows, TheGlobalExtremesOfALongSeriesAreKept) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1'000'000);
  y(123'457) = 5.0;
  y(876'543) = -4.0;
  const Eigen::VectorX<Eigen::Index> rows = min_max_rows(y);
  EXPECT_LE(rows.size(), kMaxDrawnPoints);
  EXPECT_EQ(y(rows).maxCoeff(), 5.0);
  EXPECT_EQ(y(rows).minCoeff(), -4.0);
}

TEST(PredictionFigure, A750000SampleSplitIsDrawnDecimatedAndTheCaptionSaysSo) {
  EvaluateData evaluate;
  SplitPredictions predictions;
  const Eigen::Index n = 750'000;
  predictions.target_step_m = Eigen::VectorXd::Constant(n, 2.8);
  predictions.target_step_m(400'000) = 0.0;
  predictions.predicted_step_m = Eigen::VectorXd::Constant(n, 2.7);
  predictions.abs_error_m = Eigen::VectorXd::Constant(n, 0.1);
  evaluate.predictions["test"] = predictions;
  const Figure figure = prediction_figure(evaluate, "test");
  ASSERT_EQ(figure.series.size(), 2u);
  for (const Series& series : figure.series) EXPECT_LE(series.columns.rows(), kMaxDrawnPoints);
  EXPECT_EQ(figure.series[0].columns.col(1).minCoeff(), 0.0);
  EXPECT_NE(figure.caption.find("every sample is in evaluate.h5"), std::string::npos) << figure.caption;
}

TEST(PredictionFigure, AShortSplitIsDrawnSampleBySample) {
  EvaluateData evaluate;
  SplitPredictions predictions;
  predictions.target_step_m = Eigen::VectorXd::LinSpaced(100, 2.0, 3.0);
  predictions.predicted_step_m = predictions.target_step_m;
  predictions.abs_error_m = Eigen::VectorXd::Zero(100);
  evaluate.predictions["test"] = predictions;
  const Figure figure = prediction_figure(evaluate, "test");
  EXPECT_EQ(figure.series[0].columns.rows(), 100);
  EXPECT_EQ(figure.caption.find("runs of consecutive samples"), std::string::npos);
}

}  // namespace
}  // namespace gnssguard::report
