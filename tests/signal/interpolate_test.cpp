// Tests of linear interpolation: exact samples, midpoints, no extrapolation, the sorted-query
// cursor against the single-query search, and the monotonic-time check.
#include "signal/interpolate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "core/error.hpp"
#include "io/npy.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) out[i++] = v;
  return out;
}

TEST(InterpolateLinear, ReturnsExactSampleAtSampleTime) {
  // 0.1 + 0.2 style values: an interpolation formula evaluated at a sample could round off.
  const Eigen::VectorXd t = vec({0.1, 0.3, 0.7000000000000001});
  const Eigen::VectorXd v = vec({0.1, 0.30000000000000004, -7.123456789});
  for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_EQ(interpolate_linear(t, v, t[i]), v[i]) << i;
}

TEST(InterpolateLinear, InterpolatesMidpointAndFractions) {
  const Eigen::VectorXd t = vec({0.0, 1.0, 3.0});
  const Eigen::VectorXd v = vec({10.0, 20.0, 0.0});
  EXPECT_DOUBLE_EQ(interpolate_linear(t, v, 0.5), 15.0);
  EXPECT_DOUBLE_EQ(interpolate_linear(t, v, 2.0), 10.0);
  EXPECT_DOUBLE_EQ(interpolate_linear(t, v, 2.5), 5.0);
}

TEST(InterpolateLinear, IsNaNBeforeAndAfterTheSpan) {
  const Eigen::VectorXd t = vec({1.0, 2.0});
  const Eigen::VectorXd v = vec({5.0, 6.0});
  EXPECT_TRUE(std::isnan(interpolate_linear(t, v, 0.999999)));
  EXPECT_TRUE(std::isnan(interpolate_linear(t, v, 2.000001)));
  EXPECT_TRUE(std::isnan(interpolate_linear(t, v, NAN)));
  EXPECT_TRUE(std::isnan(interpolate_linear(Eigen::VectorXd(), Eigen::VectorXd(), 0.0)));
}

TEST(InterpolateLinear, HandlesSingleSampleAndLastSample) {
  EXPECT_EQ(interpolate_linear(vec({4.0}), vec({9.0}), 4.0), 9.0);
  EXPECT_TRUE(std::isnan(interpolate_linear(vec({4.0}), vec({9.0}), 4.1)));
  EXPECT_EQ(interpolate_linear(vec({0.0, 1.0, 2.0}), vec({0.0, 1.0, 8.0}), 2.0), 8.0);
}

TEST(InterpolateLinear, RejectsMismatchedLengths) {
  try {
    interpolate_linear(vec({0.0, 1.0}), vec({0.0}), 0.5);
    FAIL() << "no error";
  } catch (const std::logic_error& error) {
    EXPECT_STREQ(error.what(), "interpolate_linear: t has 2 samples but values have 1");
  }
}

TEST(InterpolateLinearSorted, MatchesSingleQueriesBitForBit) {
  std::mt19937_64 rng(20210101);
  const int n = 500;
  Eigen::VectorXd t(n), v(n);
  double time_s = 100.0;
  for (int i = 0; i < n; ++i) {
    time_s += 0.005 + static_cast<double>(rng() % 1000) * 1e-5;  // jittered ~100 Hz clock
    t[i] = time_s;
    v[i] = static_cast<double>(rng() % 100000) * 1e-3 - 50.0;
  }
  // Queries from before the span to after it, including every 10th sample time exactly.
  std::vector<double> queries;
  for (double q = t[0] - 0.5; q < t[n - 1] + 0.5; q += 0.0371) queries.push_back(q);
  for (int i = 0; i < n; i += 10) queries.push_back(t[i]);
  queries.push_back(t[n - 1]);
  std::sort(queries.begin(), queries.end());
  const Eigen::VectorXd q =
      Eigen::Map<Eigen::VectorXd>(queries.data(), static_cast<Eigen::Index>(queries.size()));
  const Eigen::VectorXd out = interpolate_linear_sorted(t, v, q);
  int inside = 0;
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    const double expected = interpolate_linear(t, v, q[j]);
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(out[j])) << j;
    } else {
      EXPECT_EQ(out[j], expected) << j;
      ++inside;
    }
  }
  EXPECT_GT(inside, 50);
}

TEST(InterpolateLinearSorted, RepeatsEqualQueriesAndSkipsNaN) {
  const Eigen::VectorXd out = interpolate_linear_sorted(vec({0.0, 1.0, 2.0}), vec({0.0, 10.0, 20.0}),
                                                        vec({-1.0, 0.5, 0.5, NAN, 2.0, 3.0}));
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_DOUBLE_EQ(out[1], 5.0);
  EXPECT_DOUBLE_EQ(out[2], 5.0);
  EXPECT_TRUE(std::isnan(out[3]));
  EXPECT_EQ(out[4], 20.0);
  EXPECT_TRUE(std::isnan(out[5]));
}

TEST(InterpolateLinearSorted, RejectsDecreasingQueries) {
  try {
    interpolate_linear_sorted(vec({0.0, 1.0}), vec({0.0, 1.0}), vec({0.5, 0.25}));
    FAIL() << "no error";
  } catch (const std::logic_error& error) {
    EXPECT_STREQ(error.what(), "interpolate_linear_sorted: query 1 (0.25) is below query before it (0.5)");
  }
}

TEST(InterpolateColumns, InterpolatesEachColumnOfAMatrix) {
  Eigen::MatrixXd values(3, 2);
  values << 0.0, 100.0, 2.0, 200.0, 4.0, 300.0;
  const Eigen::VectorXd t = vec({0.0, 1.0, 2.0});
  const Eigen::VectorXd q = vec({0.25, 1.5});
  const Eigen::VectorXd second = interpolate_column_sorted(t, values, 1, q);
  EXPECT_DOUBLE_EQ(second[0], 125.0);
  EXPECT_DOUBLE_EQ(second[1], 250.0);
  const Eigen::MatrixXd all = interpolate_columns_sorted(t, values, q);
  EXPECT_DOUBLE_EQ(all(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(all(1, 0), 3.0);
  EXPECT_EQ(all(1, 1), second[1]);
  EXPECT_THROW(interpolate_column_sorted(t, values, 2, q), std::logic_error);
}

TEST(FirstNonIncreasingIndex, FindsRepeatsDropsAndNaN) {
  EXPECT_EQ(first_non_increasing_index(vec({0.0, 0.1, 0.2})), -1);
  EXPECT_EQ(first_non_increasing_index(Eigen::VectorXd()), -1);
  EXPECT_EQ(first_non_increasing_index(vec({0.0, 0.1, 0.1, 0.3})), 2);
  EXPECT_EQ(first_non_increasing_index(vec({0.0, 0.2, 0.1})), 2);
  EXPECT_EQ(first_non_increasing_index(vec({0.0, NAN, 0.3})), 1);
  EXPECT_EQ(first_non_increasing_index(vec({NAN})), 0);
}

TEST(InterpolateLinearSorted, CanSpeedAtFixesTracksGnssSpeedOnRealSegment) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  // CAN speed reads about 0.9% below u-blox speed on this segment (docs/synthetic-data.md: ratio 0.9915).
  const auto log = testing::real_segment_dir() / "processed_log";
  const Eigen::VectorXd can_t = npy_column(read_npy(log / "CAN/speed/t"), 0);
  const Eigen::VectorXd can_speed = npy_column(read_npy(log / "CAN/speed/value"), 0);
  const Eigen::VectorXd fix_t = npy_column(read_npy(log / "GNSS/live_gnss_ublox/t"), 0);
  const Eigen::VectorXd gnss_speed = npy_column(read_npy(log / "GNSS/live_gnss_ublox/value"), 2);
  ASSERT_EQ(first_non_increasing_index(can_t), -1);
  const Eigen::VectorXd at_fix = interpolate_linear_sorted(can_t, can_speed, fix_t);
  double ratio_sum = 0.0;
  int count = 0;
  for (Eigen::Index i = 0; i < at_fix.size(); ++i) {
    if (std::isnan(at_fix[i])) continue;
    ratio_sum += at_fix[i] / gnss_speed[i];
    ++count;
  }
  EXPECT_GT(count, 570);
  EXPECT_NEAR(ratio_sum / count, 0.991, 0.003);
}

}  // namespace
}  // namespace gnssguard
