// The heading source as the detectors choose it: [detect] heading_source, MotionOptions and the
// monitor's options for a fused rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/registry/detect_options.hpp"
#include "detection/signals/motion_residuals.hpp"
#include "heading/heading_drive.hpp"

namespace gnssguard {
namespace {

TEST(HeadingSource, FusedIsTheFusionsRateAndGyroStaysTheGyroMinusItsBias) {
  const auto drive = testing::heading_drive({.duration_s = 30.0});
  MotionOptions motion;
  motion.gyro_bias_radps = 0.01;
  const Eigen::VectorXd gyro = heading_rate_radps(drive.input, motion);
  EXPECT_EQ(gyro, (drive.input.gyro_down_radps.array() - 0.01).matrix());
  motion.heading_source = HeadingSource::fused;
  EXPECT_EQ(heading_rate_radps(drive.input, motion),
            fuse_heading_rate(drive.input, motion.heading_fusion, motion.speed_scale).rate_radps);
}

TEST(HeadingSource, DetectReadsItOnceAndNamesTheChoicesOfABadOne) {
  EXPECT_EQ(DetectOptions::from_manifest(Manifest::parse("[detect]\n", "m.toml").section("detect"))
                .residuals.heading_source,
            HeadingSource::gyro);
  const Manifest fused = Manifest::parse("[detect]\nheading_source = \"fused\"\n", "m.toml");
  EXPECT_EQ(DetectOptions::from_manifest(fused.section("detect")).residuals.heading_source,
            HeadingSource::fused);
  const Manifest bad = Manifest::parse("[detect]\nheading_source = \"compass\"\n", "m.toml");
  try {
    DetectOptions::from_manifest(bad.section("detect"));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.dataset()).find("detect.heading_source"), std::string::npos);
    EXPECT_NE(error.reason().find("fused"), std::string::npos) << error.reason();
  }
}

TEST(HeadingSource, TheMonitorStartsWithoutABiasAndTakesTheFusedSigmaAsCorrelatedNoise) {
  MonitorOptions options;
  options.initial_gyro_bias_radps = 0.02;
  EXPECT_EQ(options_for_fused_rate(options).initial_gyro_bias_radps, 0.0);
  // Per sample (sigma x spacing)^2 summed over 1 s of 10 Hz samples is 2 x 0.3 s x sigma^2.
  const double sample_sigma = fused_rate_sample_sigma_radps(0.004, 0.1, 0.3);
  EXPECT_NEAR(10.0 * std::pow(sample_sigma * 0.1, 2), 2.0 * 0.3 * 0.004 * 0.004, 1e-15);
  EXPECT_EQ(fused_rate_sample_sigma_radps(0.004, 0.0, 0.3), 0.0);
}

}  // namespace
}  // namespace gnssguard
