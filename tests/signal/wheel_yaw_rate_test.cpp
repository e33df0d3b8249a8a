// The rear-wheel yaw rate (signal/wheel_yaw_rate.hpp): its sign, and what it measures once align
// has put the rear wheel speeds at the fixes: the real comma minute's gyro, and a synthetic car's
// true yaw rate within the wheel-speed noise its profile sets.
#include "signal/wheel_yaw_rate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "align/align.hpp"
#include "core/error.hpp"
#include "ingest/segment_reader.hpp"
#include "support/test_support.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard {
namespace {

TEST(RearWheelYawRate, TheLeftWheelFasterIsARightTurnClockwisePositive) {
  EXPECT_NEAR(rear_wheel_yaw_rate_radps(10.16, 10.0, 1.6), 0.1, 1e-12);
  EXPECT_NEAR(rear_wheel_yaw_rate_radps(10.0, 10.16, 1.6), -0.1, 1e-12);
  const Eigen::Vector2d left(5.0, 5.08), right(5.0, 5.0);
  const Eigen::VectorXd rate = rear_wheel_yaw_rate_radps(left, right);
  EXPECT_DOUBLE_EQ(rate[0], 0.0);
  EXPECT_NEAR(rate[1], 0.08 / kRearTrackWidthM, 1e-12);
}

TEST(RearWheelYawRate, SpeedsOfDifferentLengthsAreADataError) {
  EXPECT_THROW(rear_wheel_yaw_rate_radps(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)), DataError);
  EXPECT_THROW(rear_wheel_yaw_rate_radps(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2), 0.0),
               NumericError);
}

// The centred mean over [t - 0.5 s, t + 0.5 s] of each fix whose window lies inside the segment.
Eigen::VectorXd one_second_means(const Eigen::VectorXd& t_s, const Eigen::VectorXd& value) {
  Eigen::VectorXd mean = Eigen::VectorXd::Constant(t_s.size(), NAN);
  for (Eigen::Index i = 0; i < t_s.size(); ++i) {
    if (t_s[i] - 0.5 < t_s[0] || t_s[i] + 0.5 > t_s[t_s.size() - 1]) continue;
    double sum = 0.0;
    int count = 0;
    for (Eigen::Index j = 0; j < t_s.size(); ++j) {
      if (t_s[j] >= t_s[i] - 0.5 && t_s[j] < t_s[i] + 0.5) sum += value[j], ++count;
    }
    mean[i] = sum / count;
  }
  return mean;
}

struct Agreement {
  double correlation = 0.0;
  double residual_mean_radps = 0.0;
  double residual_sd_radps = 0.0;
};

// Of the wheels' yaw rate with the reference, over the moving fixes where both are finite (a
// standing synthetic car's wheels read 0 without noise).
Agreement agreement(const Eigen::VectorXd& wheels, const Eigen::VectorXd& reference,
                    const Eigen::VectorXd& speed_mps) {
  double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (Eigen::Index i = 0; i < wheels.size(); ++i) {
    if (!std::isfinite(wheels[i]) || !std::isfinite(reference[i]) || !(speed_mps[i] > 1.0)) continue;
    const double a = wheels[i], b = reference[i];
    n += 1, sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
  }
  const double cov = sab / n - sa / n * sb / n, var_a = saa / n - sa * sa / n / n;
  const double var_b = sbb / n - sb * sb / n / n;
  return {cov / std::sqrt(var_a * var_b), (sa - sb) / n, std::sqrt(var_a + var_b - 2.0 * cov)};
}

AlignedSegment aligned(const std::filesystem::path& segment_dir) {
  AlignedSegmentSummary summary;
  return align_segment(read_segment(segment_dir), AlignOptions{}, summary);
}

TEST(RearWheelYawRate, FollowsTheGyroOnTheRealCommaMinute) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const AlignedSegment segment = aligned(testing::real_segment_dir());
  ASSERT_TRUE(segment.has_rear_wheel_speeds());
  const Eigen::VectorXd wheels =
      rear_wheel_yaw_rate_radps(segment.wheel_speed_rear_left_mps, segment.wheel_speed_rear_right_mps);
  // Measured (docs/noise-models.md, "Rear wheel speeds"): the almost straight minute's gyro moves
  // by 0.0046 rad/s (sd), under the wheels' noise per fix (residual 0.0080 rad/s, correlation 0.39);
  // over 1 s the noise falls to 0.0023 rad/s and the correlation rises to 0.80.
  const Agreement raw = agreement(wheels, segment.gyro_down_radps, segment.can_speed_mps);
  EXPECT_NEAR(raw.correlation, 0.389, 0.02);
  EXPECT_NEAR(raw.residual_sd_radps, 0.0080, 0.0005);
  const Agreement smoothed =
      agreement(one_second_means(segment.t_boot_s, wheels),
                one_second_means(segment.t_boot_s, segment.gyro_down_radps), segment.can_speed_mps);
  EXPECT_NEAR(smoothed.correlation, 0.797, 0.02);
  EXPECT_NEAR(smoothed.residual_sd_radps, 0.0023, 0.0002);
}

TEST(RearWheelYawRate, MatchesTheSyntheticCarsYawRateWithinItsWheelNoise) {
  const testing::ScratchDir dir("wheel-yaw-rate");
  synth::SynthOptions options;
  options.output_dir = dir / "tree";
  options.road = "urban";
  options.segments = 1;
  options.segments_per_route = 1;
  options.seed = 2;
  // A gyro without noise or bias (and a quantum of 1e-9 rad/s) reads the true clockwise yaw rate.
  synth::SensorParameters& sensors = options.profile.sensors;
  sensors.gyro_noise_radps = {0.0, 0.0, 0.0};
  sensors.gyro_bias_radps = {0.0, 0.0, 0.0};
  sensors.gyro_quantum_radps = 1e-9;
  const synth::SynthSummary summary = synth::write_synthetic_tree(options);
  const AlignedSegment segment = aligned(summary.segment_dirs.at(0));
  ASSERT_TRUE(segment.has_rear_wheel_speeds());
  const Eigen::VectorXd wheels =
      rear_wheel_yaw_rate_radps(segment.wheel_speed_rear_left_mps, segment.wheel_speed_rear_right_mps);
  const Agreement raw = agreement(wheels, segment.gyro_down_radps, segment.can_speed_mps);
  // Each wheel's white noise over the track, averaged over the epoch: x sqrt(CAN period / epoch).
  const double fix_noise_radps = std::sqrt(2.0) * sensors.wheel_speed_noise_mps / kRearTrackWidthM *
                                 std::sqrt(sensors.can_period_s / sensors.gnss_period_s);
  EXPECT_NEAR(raw.residual_sd_radps, fix_noise_radps, 0.1 * fix_noise_radps);
  // The rear wheels' tyre radii (0.9991 and 0.9987 of the mean) at urban speeds: a few mrad/s.
  EXPECT_LT(std::abs(raw.residual_mean_radps), 0.005);
  const Agreement smoothed =
      agreement(one_second_means(segment.t_boot_s, wheels),
                one_second_means(segment.t_boot_s, segment.gyro_down_radps), segment.can_speed_mps);
  EXPECT_GT(smoothed.correlation, 0.95);
}

}  // namespace
}  // namespace gnssguard
