// Aligning CAN/IMU at GNSS fixes: the real segment's known facts, a hand-computed interpolation,
// and fixes outside the sensor span dropped rather than extrapolated.
#include "align/align.hpp"

#include <gtest/gtest.h>

#include "ingest/segment_reader.hpp"
#include "signal/interpolate.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

TEST(AlignSegment, RealSegmentKeepsAllFixesAndMarksNineteenDroppedEpochs) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const SegmentStreams streams = read_segment(testing::real_segment_dir());
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(streams, AlignOptions{}, summary);
  EXPECT_EQ(segment.fix_count(), 579);
  EXPECT_EQ(summary.fixes_dropped_outside_span, 0u);
  EXPECT_EQ(summary.gaps, 19u);
  int steps_of_100_ms = 0, steps_of_200_ms = 0;
  for (Eigen::Index i = 0; i + 1 < segment.fix_count(); ++i) {
    if (std::abs(segment.dt_s[i] - 0.1) < 1e-6) ++steps_of_100_ms;
    if (std::abs(segment.dt_s[i] - 0.2) < 1e-6) ++steps_of_200_ms;
  }
  EXPECT_EQ(steps_of_100_ms, 578 - 19);
  EXPECT_EQ(steps_of_200_ms, 19);
  EXPECT_TRUE(std::isnan(segment.dt_s[578]));
  EXPECT_TRUE(segment.has_gyro());
}

TEST(AlignSegment, CanSpeedAtAFixMatchesAHandInterpolation) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const SegmentStreams streams = read_segment(testing::real_segment_dir());
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(streams, AlignOptions{}, summary);
  const Eigen::Index fix = 250;
  const double t_fix = streams.gnss_ublox.t_boot_s[fix];
  const Eigen::VectorXd& t = streams.can_speed.t_boot_s;
  Eigen::Index j = 0;
  while (t[j + 1] < t_fix) ++j;
  const double weight = (t_fix - t[j]) / (t[j + 1] - t[j]);
  const double expected =
      streams.can_speed.value(j, 0) * (1.0 - weight) + streams.can_speed.value(j + 1, 0) * weight;
  EXPECT_NEAR(segment.can_speed_mps[fix], expected, 1e-12);
}

TEST(AlignSegment, RearWheelSpeedsAtAFixAreTheirMeanOverTheEpochAroundIt) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  SegmentStreams streams = read_segment(testing::real_segment_dir());
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(streams, AlignOptions{}, summary);
  ASSERT_TRUE(segment.has_rear_wheel_speeds());
  const Eigen::Index fix = 250;
  const double t_fix = streams.gnss_ublox.t_boot_s[fix];
  const SensorStream& wheels = *streams.wheel_speed;
  for (const auto& [column, aligned] : {std::pair{kWheelRearLeft, &segment.wheel_speed_rear_left_mps},
                                        std::pair{kWheelRearRight, &segment.wheel_speed_rear_right_mps}}) {
    // The interpolated speed averaged at 10000 midpoints of [fix - 50 ms, fix + 50 ms] (epoch 0.1 s).
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(10000, t_fix - 0.05 + 5e-6, t_fix + 0.05 - 5e-6);
    const double expected = interpolate_linear_sorted(wheels.t_boot_s, wheels.value.col(column), t).mean();
    EXPECT_NEAR((*aligned)[fix], expected, 1e-6) << column;
  }
  // Without the stream the segment has none, and the other columns are the same.
  streams.wheel_speed.reset();
  const AlignedSegment without = align_segment(streams, AlignOptions{}, summary);
  EXPECT_FALSE(without.has_rear_wheel_speeds());
  EXPECT_EQ(without.can_speed_mps, segment.can_speed_mps);
}

TEST(AlignSegment, FixesOutsideTheSensorSpanAreDroppedAndCounted) {
  SegmentStreams streams;
  streams.source = "synthetic";
  streams.gnss_ublox.t_boot_s = Eigen::VectorXd::LinSpaced(10, 0.0, 0.9);
  streams.gnss_ublox.value = Eigen::MatrixXd::Zero(10, 6);
  for (int i = 0; i < 10; ++i) streams.gnss_ublox.value(i, kGnssUtcMs) = 1000.0 + 100.0 * i;
  auto stream = [](double begin, double end) {
    SensorStream s;
    s.t_boot_s = Eigen::VectorXd::LinSpaced(50, begin, end);
    s.value = Eigen::MatrixXd::Ones(50, 3);
    return s;
  };
  streams.can_speed = stream(0.25, 0.95);
  streams.can_steering = stream(0.0, 0.95);
  streams.accelerometer = stream(0.0, 0.65);
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(streams, AlignOptions{}, summary);
  EXPECT_EQ(segment.fix_count(), 4);  // fixes at 0.3, 0.4, 0.5, 0.6 s
  EXPECT_EQ(summary.fixes_dropped_outside_span, 6u);
  EXPECT_DOUBLE_EQ(segment.t_boot_s[0], 0.3);
}

TEST(AlignSegment, LatencyShiftsTheInterpolationTime) {
  SegmentStreams streams;
  streams.gnss_ublox.t_boot_s = Eigen::VectorXd::LinSpaced(3, 1.0, 1.2);
  streams.gnss_ublox.value = Eigen::MatrixXd::Zero(3, 6);
  for (int i = 0; i < 3; ++i) streams.gnss_ublox.value(i, kGnssUtcMs) = 100.0 * i;
  SensorStream ramp;
  ramp.t_boot_s = Eigen::VectorXd::LinSpaced(31, 0.0, 3.0);
  ramp.value = ramp.t_boot_s;  // value = time
  streams.can_speed = ramp;
  streams.can_steering = ramp;
  SensorStream accel = ramp;
  accel.value = Eigen::MatrixXd::Zero(31, 3);
  streams.accelerometer = accel;
  AlignOptions options;
  options.latency_s = 0.05;
  AlignedSegmentSummary summary;
  const AlignedSegment segment = align_segment(streams, options, summary);
  EXPECT_NEAR(segment.can_speed_mps[0], 1.05, 1e-12);
}

}  // namespace
}  // namespace gnssguard
