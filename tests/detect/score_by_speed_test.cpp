// Clean test scores by CAN speed (evaluation/score_by_speed.hpp), on hand-made stretches.
#include "detection/evaluation/score_by_speed.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace gnssguard {
namespace {

Eigen::Index bin_of(const NamedMatrix& table, double speed_low_mps) {
  for (Eigen::Index b = 0; b < table.values.rows(); ++b) {
    if (table.values(b, table.column_index("speed_low_mps")) == speed_low_mps) return b;
  }
  return -1;
}

TEST(ScoreBySpeed, BinsEachFixByItsCanSpeedAsAMultipleOfTheThreshold) {
  const std::vector<CleanScores> scores = {{(Eigen::VectorXd(3) << 1.0, 2.0, 3.0).finished(), 60.0},
                                           {(Eigen::VectorXd(2) << 4.0, 5.0).finished(), 60.0}};
  const std::vector<Eigen::VectorXd> speeds = {(Eigen::VectorXd(3) << 0.1, 1.0, 10.0).finished(),
                                               (Eigen::VectorXd(2) << 11.0, 55.0).finished()};
  const NamedMatrix table = score_by_speed(scores, speeds, 2.0);
  ASSERT_EQ(table.values.rows(), static_cast<Eigen::Index>(score_by_speed_edges_mps().size() - 1));
  const Eigen::Index standing = bin_of(table, 0.0), crawling = bin_of(table, 0.3), town = bin_of(table, 8.0),
                     last = bin_of(table, 30.0);
  EXPECT_EQ(table.values(standing, table.column_index("fixes")), 1.0);
  EXPECT_EQ(table.values(standing, table.column_index("max_score_ratio")), 0.5);
  EXPECT_EQ(table.values(crawling, table.column_index("median_score_ratio")), 1.0);
  // 10 and 11 m/s share a bin: scores 3 and 4, ratios 1.5 and 2.
  EXPECT_EQ(table.values(town, table.column_index("fixes")), 2.0);
  EXPECT_DOUBLE_EQ(table.values(town, table.column_index("median_score_ratio")), 1.75);
  EXPECT_DOUBLE_EQ(table.values(town, table.column_index("p99_score_ratio")), 1.5 + 0.99 * 0.5);
  EXPECT_EQ(table.values(town, table.column_index("max_score_ratio")), 2.0);
  EXPECT_EQ(table.values(last, table.column_index("max_score_ratio")), 2.5)
      << "speeds above the last edge go to the last bin";
  const Eigen::Index empty = bin_of(table, 16.0);
  EXPECT_EQ(table.values(empty, table.column_index("fixes")), 0.0);
  EXPECT_TRUE(std::isnan(table.values(empty, table.column_index("p99_score_ratio"))));
}

TEST(ScoreBySpeed, UnscoredFixesAreLeftOutAndAnInfiniteThresholdGivesRawScores) {
  const std::vector<CleanScores> scores = {{(Eigen::VectorXd(2) << NAN, 3.0).finished(), 60.0}};
  const std::vector<Eigen::VectorXd> speeds = {(Eigen::VectorXd(2) << 1.0, 1.0).finished()};
  const NamedMatrix table = score_by_speed(scores, speeds, INFINITY);
  const Eigen::Index crawling = bin_of(table, 0.3);
  EXPECT_EQ(table.values(crawling, table.column_index("fixes")), 1.0);
  EXPECT_EQ(table.values(crawling, table.column_index("max_score_ratio")), 3.0);
}

TEST(ScoreBySpeed, StretchesOfOtherShapesThanTheirSpeedsAreADataError) {
  const std::vector<CleanScores> scores = {{Eigen::VectorXd::Zero(3), 60.0}};
  EXPECT_THROW(score_by_speed(scores, {Eigen::VectorXd::Zero(2)}, 1.0), DataError);
  EXPECT_THROW(score_by_speed(scores, {}, 1.0), DataError);
}

}  // namespace
}  // namespace gnssguard
