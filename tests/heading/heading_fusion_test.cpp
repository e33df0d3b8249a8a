// The heading-rate fusion on small synthetic drives: what fusing buys over a phone gyro, what it
// learns of the steering model, how it treats a broken source and a drive without some sources.
#include "detection/heading/heading_fusion.hpp"

#include <gtest/gtest.h>

#include "heading/heading_drive.hpp"

namespace gnssguard {
namespace {

using testing::heading_drive;
using testing::HeadingDriveOptions;
using testing::rms_from;
using S = HeadingState;

constexpr Eigen::Index kSettled = 600;  // after the first minute (10 s standing, first turns)

TEST(HeadingFusion, FusedRateIsFarCloserToTheTruthThanAWobblingPhoneGyro) {
  const auto drive = heading_drive();
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, HeadingFusionOptions{});
  const double gyro_rms = rms_from(drive.input.gyro_down_radps, drive.true_rate_radps, kSettled);
  const double fused_rms = rms_from(fused.rate_radps, drive.true_rate_radps, kSettled);
  EXPECT_GT(gyro_rms, 0.03);
  EXPECT_LT(fused_rms, 0.2 * gyro_rms) << "gyro " << gyro_rms << ", fused " << fused_rms;
  // Its sigma is honest to within a factor of two or so.
  const double mean_sigma = fused.sigma_radps.tail(fused.sigma_radps.size() - kSettled).mean();
  EXPECT_GT(mean_sigma, 0.4 * fused_rms);
  EXPECT_LT(mean_sigma, 3.0 * fused_rms);
}

TEST(HeadingFusion, LearnsTheSteeringOffsetAndRatioWithinTheirPriors) {
  // A car's IMU: a phone's wobble would leave the offset uncertain by about a degree (its rate is
  // what a wobbling gyro averages to over a few minutes of straight driving).
  HeadingDriveOptions o;
  o.duration_s = 400.0;
  o.gyro_wobble_radps = 0.003;
  const auto drive = heading_drive(o);
  HeadingFusionOptions options;
  options.gyro.wobble_radps = 0.003;
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, options);
  EXPECT_NEAR(fused.final_state[S::steering_offset], o.steering_offset_deg, 0.3);
  // The rate scales with 1 / ratio: a ratio 5 % high is a gain of 1/1.05 - 1 on the nominal one.
  const double gain = kSteeringRatio / o.steering_ratio - 1.0;
  EXPECT_NEAR(fused.final_state[S::steering_gain], gain, 0.02);
  EXPECT_GE(fused.final_state[S::understeer_gradient], options.steering.min_understeer_rad_per_mps2);
  EXPECT_LE(fused.final_state[S::understeer_gradient], options.steering.max_understeer_rad_per_mps2);
  EXPECT_NEAR(fused.final_state[S::gyro_scale], o.gyro_scale - 1.0, 0.03);
  EXPECT_NEAR(fused.final_state[S::wheel_radius_difference], o.wheel_radius_difference, 3e-4);
}

TEST(HeadingFusion, StandingStillMakesTheGyroBiasObservable) {
  HeadingDriveOptions o;
  o.gyro_bias_radps = 0.01;
  o.gyro_wobble_radps = 0.0;
  o.with_wheels = false;
  o.duration_s = 9.0;  // standing throughout
  HeadingFusionOptions options;
  options.gyro.wobble_radps = 0.003;  // a car's IMU: a phone's wobble hides a bias for longer
  const FusedHeadingRate fused = fuse_heading_rate(heading_drive(o).input, options);
  EXPECT_NEAR(fused.final_state[S::gyro_bias], 0.01, 0.002);
  EXPECT_NEAR(fused.rate_radps.tail(1)[0], 0.0, 0.003);
}

TEST(HeadingFusion, AStuckSteeringSourceIsHeldOutAndItsStatusSaysSo) {
  auto drive = heading_drive();
  const Eigen::Index stuck_from = 1000;
  for (Eigen::Index i = stuck_from; i < drive.input.fix_count(); ++i)
    drive.input.steering_deg[i] = drive.input.steering_deg[stuck_from];
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, HeadingFusionOptions{});
  EXPECT_EQ(fused.steering[stuck_from - 1].time_out_count, 0u);
  EXPECT_GT(fused.steering.back().time_out_count, 0u);
  EXPECT_GT(fused.steering.back().rejected_count, 0u);
  EXPECT_EQ(fused.gyro.back().time_out_count, 0u);
  EXPECT_EQ(fused.wheel_speed.back().time_out_count, 0u);
  // The gyro and the wheels carry the rate: the stuck steering costs at most twice what none would
  // (each re-admission after a hold-out lasts until the next turn shows it stuck).
  DetectorInput no_steering = drive.input;
  no_steering.steering_deg.resize(0);
  const FusedHeadingRate without = fuse_heading_rate(no_steering, HeadingFusionOptions{});
  EXPECT_LT(rms_from(fused.rate_radps, drive.true_rate_radps, stuck_from),
            2.0 * rms_from(without.rate_radps, drive.true_rate_radps, stuck_from));
}

TEST(HeadingFusion, AGyroWhoseBiasJumpsIsRejected) {
  auto drive = heading_drive();
  for (Eigen::Index i = 1000; i < drive.input.fix_count(); ++i) drive.input.gyro_down_radps[i] += 0.3;
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, HeadingFusionOptions{});
  EXPECT_EQ(fused.gyro[999].rejected_count, fused.gyro[900].rejected_count);
  EXPECT_GT(fused.gyro.back().time_out_count, 0u);
  EXPECT_EQ(fused.steering.back().time_out_count, 0u);
  DetectorInput no_gyro = drive.input;
  no_gyro.gyro_down_radps.resize(0);
  const FusedHeadingRate without = fuse_heading_rate(no_gyro, HeadingFusionOptions{});
  EXPECT_LT(rms_from(fused.rate_radps, drive.true_rate_radps, 1000),
            2.0 * rms_from(without.rate_radps, drive.true_rate_radps, 1000));
}

TEST(HeadingFusion, WithoutAGyroItRunsOnSteeringAndWheels) {
  HeadingDriveOptions o;
  o.with_gyro = false;
  const auto drive = heading_drive(o);
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, HeadingFusionOptions{});
  for (const HeadingSourceStatus& s : fused.gyro) ASSERT_FALSE(s.present);
  EXPECT_GT(fused.steering.back().fused_count, 1000u);
  EXPECT_LT(rms_from(fused.rate_radps, drive.true_rate_radps, kSettled), 0.02);
}

TEST(HeadingFusion, WithSteeringAloneItRunsOnTheModelWithinItsPriors) {
  HeadingDriveOptions o;
  o.with_gyro = false;
  o.with_wheels = false;
  const auto drive = heading_drive(o);
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, HeadingFusionOptions{});
  for (const HeadingSourceStatus& s : fused.wheel_speed) ASSERT_FALSE(s.present);
  EXPECT_TRUE(fused.rate_radps.allFinite());
  // Nothing tells the ratio from the truth: the error is the model's 5 % and the offset, no more.
  EXPECT_LT(rms_from(fused.rate_radps, drive.true_rate_radps, kSettled), 0.03);
}

TEST(HeadingFusion, WithoutWheelSpeedsTheGyroAndSteeringStillBeatTheGyro) {
  HeadingDriveOptions o;
  o.with_wheels = false;
  const auto drive = heading_drive(o);
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, HeadingFusionOptions{});
  for (const HeadingSourceStatus& s : fused.wheel_speed) ASSERT_FALSE(s.present);
  const double gyro_rms = rms_from(drive.input.gyro_down_radps, drive.true_rate_radps, kSettled);
  EXPECT_LT(rms_from(fused.rate_radps, drive.true_rate_radps, kSettled), 0.3 * gyro_rms);
}

TEST(HeadingFusion, TheStreamingPushGivesTheBatchNumbers) {
  const auto drive = heading_drive();
  const FusedHeadingRate batch = fuse_heading_rate(drive.input, HeadingFusionOptions{});
  HeadingFusion fusion{HeadingFusionOptions{}};
  for (Eigen::Index i = 0; i < drive.input.fix_count(); ++i)
    ASSERT_EQ(fusion.push(heading_sample(drive.input, i)).rate_radps, batch.rate_radps[i]) << i;
}

TEST(HeadingFusion, EachSourcesLearntNoiseStaysWithinItsBounds) {
  HeadingDriveOptions o;
  o.wheel_noise_mps = 2.0;  // far noisier than a wheel sensor: the cap holds
  const auto drive = heading_drive(o);
  const HeadingFusionOptions options;
  const FusedHeadingRate fused = fuse_heading_rate(drive.input, options);
  EXPECT_LE(fused.wheel_speed.back().noise_sigma_radps, options.wheel_speed.max_noise_sigma_radps);
  EXPECT_GE(fused.gyro.back().noise_sigma_radps, options.gyro.min_noise_sigma_radps);
}

TEST(HeadingFusionOptions, ABadFieldNamesItself) {
  HeadingFusionOptions options;
  options.gyro.noise_sigma_radps = 1.0;
  EXPECT_THROW(
      {
        try {
          options.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("gyro.noise_sigma_radps"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace gnssguard
