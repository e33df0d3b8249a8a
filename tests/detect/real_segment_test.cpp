// Detector physics on the real comma2k19 segment: the clean residuals the DESIGN notes describe,
// and attacks on top of real sensor noise.
#include <gtest/gtest.h>

#include <algorithm>

#include "align/align.hpp"
#include "attack/scenario.hpp"
#include "detection/detectors/motion/motion_detectors.hpp"
#include "detection/detectors/step_distance/step_detectors.hpp"
#include "detection/evaluation/metrics.hpp"
#include "detection/noise/noise_fit.hpp"
#include "detection/thresholds/threshold_rule.hpp"
#include "ingest/segment_reader.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

const AlignedSegment& real_segment() {
  static const AlignedSegment segment = [] {
    AlignedSegmentSummary summary;
    return align_segment(read_segment(testing::real_segment_dir()), AlignOptions{}, summary);
  }();
  return segment;
}

// The physics baseline of the DESIGN: GNSS speed x dt predicts the step to about a centimetre.
Eigen::VectorXd speed_times_dt(const AlignedSegment& s) {
  Eigen::VectorXd predicted = Eigen::VectorXd::Zero(s.fix_count());
  for (Eigen::Index i = 0; i + 1 < s.fix_count(); ++i) {
    predicted[i] = 0.5 * (s.gnss_speed_mps[i] + s.gnss_speed_mps[i + 1]) * s.dt_s[i];
  }
  return predicted;
}

MotionOptions real_motion_options(const DetectorInput& clean) {
  MotionOptions options;
  options.gyro_bias_radps = estimate_gyro_bias_radps(clean, options, 0, clean.fix_count() - 1);
  options.speed_scale = fit_speed_scale(clean, 0, clean.fix_count() - 1);
  options.noise = fit_noise_model({clean}, options).model;
  return options;
}

TEST(RealSegment, GyroDownAxisIsClockwiseHeadingRateWithSmallBias) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const AlignedSegment& s = real_segment();
  ASSERT_TRUE(s.has_gyro());
  const DetectorInput clean = make_detector_input(s, s.lat_deg, s.lon_deg, speed_times_dt(s));
  MotionOptions options = real_motion_options(clean);
  EXPECT_LT(std::abs(options.gyro_bias_radps), 1.5e-3);
  EXPECT_NEAR(options.speed_scale, 1.009, 0.005);  // CAN reads about 0.9% low
  const double with_sign =
      finite_percentile(run_heading_detector(clean, options, 0).residual.cwiseAbs(), 100);
  RecordProperty("gyro_bias_radps", std::to_string(options.gyro_bias_radps));
  RecordProperty("speed_scale", std::to_string(options.speed_scale));
  RecordProperty("max_heading_residual_deg", std::to_string(with_sign));
  RecordProperty(
      "max_displacement_residual_m",
      std::to_string(finite_percentile(run_displacement_detector(clean, options, 0).residual, 100)));
  EXPECT_LT(with_sign, 2.6);  // DESIGN: under about 2.4 deg over 1 s
  // The opposite sign convention fits worse: the sign is checked, not assumed.
  DetectorInput flipped = clean;
  flipped.gyro_down_radps = -clean.gyro_down_radps;
  MotionOptions flipped_options = options;
  flipped_options.gyro_bias_radps = -options.gyro_bias_radps;
  const Eigen::VectorXd flipped_score = run_heading_detector(flipped, flipped_options, 0).score;
  const Eigen::VectorXd score = run_heading_detector(clean, options, 0).score;
  EXPECT_LT(finite_percentile(score, 90), finite_percentile(flipped_score, 90));
}

TEST(RealSegment, CleanDriveRaisesNoAlarmWithGapsAndRotateAttackIsCaughtWithinHalfASecond) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const AlignedSegment& s = real_segment();
  const DetectorInput clean = make_detector_input(s, s.lat_deg, s.lon_deg, speed_times_dt(s));
  const MotionOptions options = real_motion_options(clean);
  const StepResidualOptions steps{GapPolicy::as_is, 0.1, {}, 1.0};  // speed x dt already knows dt
  const double step_threshold =
      calibrate_threshold(step_residuals_m(clean, steps).cwiseAbs(), parse_threshold_rule("max*1.2"));
  EXPECT_LT(step_threshold, 0.15);  // centimetres, not the paper's 1.565 m
  const DetectorOutput paper = run_paper_detector(clean, {});
  EXPECT_EQ(std::count(paper.alarm.begin(), paper.alarm.end(), 1), 0);
  // In sigmas of the noise model fitted on this minute: the clean maximum is about 3.
  const double heading_threshold = 4.0;
  const DetectorOutput clean_heading = run_heading_detector(clean, options, heading_threshold);
  EXPECT_EQ(std::count(clean_heading.alarm.begin(), clean_heading.alarm.end(), 1), 0);

  ScenarioSpec spec;
  spec.name = "rotate";
  spec.parameters = RotateParameters{.rate_degps = 10.0};
  spec.onset_s = 20.0;
  const SpoofedTrack fake = inject_attack(s, spec, nullptr);
  const DetectorInput attacked = make_detector_input(s, fake.lat_deg, fake.lon_deg, speed_times_dt(s));
  const AttackDetection by_step =
      score_attack(s.t_boot_s, s.lat_deg, s.lon_deg, fake, run_paper_detector(attacked, {}).alarm);
  EXPECT_FALSE(by_step.detected);  // step lengths are kept: the paper's detector is blind to it
  const AttackDetection by_heading =
      score_attack(s.t_boot_s, s.lat_deg, s.lon_deg, fake,
                   run_heading_detector(attacked, options, heading_threshold).alarm);
  RecordProperty("step_threshold_m", std::to_string(step_threshold));
  RecordProperty("rotate_heading_time_to_detect_s", std::to_string(by_heading.time_to_detect_s));
  RecordProperty("clean_heading_max_sigma", std::to_string(finite_percentile(clean_heading.score, 100)));
  EXPECT_TRUE(by_heading.detected);
  EXPECT_LE(by_heading.time_to_detect_s, 0.55);
  EXPECT_EQ(by_heading.false_alarms_before_onset, 0u);
}

}  // namespace
}  // namespace gnssguard
