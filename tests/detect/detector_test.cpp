// Tests of the step-distance and motion detectors on a synthetic drive with dropped epochs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "attack/scenario.hpp"
#include "attack/synthetic_drive.hpp"
#include "detection/detectors/motion/motion_detectors.hpp"
#include "detection/detectors/step_distance/step_detectors.hpp"
#include "detection/evaluation/metrics.hpp"
#include "detection/thresholds/threshold_rule.hpp"

namespace gnssguard {
namespace {

// A model that predicts a nominal 0.1 s step from speed (it does not know dt), like the paper's LSTM.
Eigen::VectorXd nominal_step_prediction(const AlignedSegment& s) {
  Eigen::VectorXd predicted(s.fix_count());
  for (Eigen::Index i = 0; i < s.fix_count(); ++i) {
    const double next = i + 1 < s.fix_count() ? s.can_speed_mps[i + 1] : s.can_speed_mps[i];
    predicted[i] = 0.5 * (s.can_speed_mps[i] + next) * 0.1;
  }
  return predicted;
}

DetectorInput clean_input(const AlignedSegment& s) {
  return make_detector_input(s, s.lat_deg, s.lon_deg, nominal_step_prediction(s));
}
DetectorInput spoofed_input(const AlignedSegment& s, const SpoofedTrack& fake) {
  return make_detector_input(s, fake.lat_deg, fake.lon_deg, nominal_step_prediction(s));
}

std::size_t alarm_count(const DetectorOutput& out) {
  return std::count(out.alarm.begin(), out.alarm.end(), 1);
}

testing::DriveOptions noisy(std::uint64_t seed) {
  testing::DriveOptions o;
  o.position_noise_m = 0.01;
  o.gyro_bias_radps = 5e-4;
  o.seed = seed;
  return o;
}

ScenarioSpec scenario(AttackParameters parameters, double onset_s) {
  ScenarioSpec spec;
  spec.name = "t";
  spec.parameters = parameters;
  spec.onset_s = onset_s;
  return spec;
}

TEST(StepDetector, PaperDetectorCatchesJumpAboveGammaOnFirstSpoofedFixButNotBelow) {
  const AlignedSegment clean = testing::synthetic_drive();
  ScenarioSpec spec = scenario(JumpParameters{}, 10.0);
  JumpParameters& jump = std::get<JumpParameters>(spec.parameters);
  const PaperDetectorOptions paper;
  ASSERT_DOUBLE_EQ(paper.gamma_m(), 1.565);
  jump.bearing_deg = clean.bearing_deg[100];  // along the course: the step grows by the offset
  jump.offset_m = 1.7;
  const SpoofedTrack above = inject_attack(clean, spec, nullptr);
  const DetectorOutput out = run_paper_detector(spoofed_input(clean, above), paper);
  const AttackDetection d = score_attack(clean.t_boot_s, clean.lat_deg, clean.lon_deg, above, out.alarm);
  EXPECT_TRUE(d.detected);
  EXPECT_EQ(d.first_detection_fix, above.onset_fix);
  EXPECT_EQ(d.time_to_detect_s, 0.0);
  EXPECT_EQ(alarm_count(out), 1u);  // afterwards the offset is kept and steps are true again

  jump.offset_m = 1.4;
  const SpoofedTrack below = inject_attack(clean, spec, nullptr);
  EXPECT_EQ(alarm_count(run_paper_detector(spoofed_input(clean, below), paper)), 0u);
}

TEST(StepDetector, DroppedEpochsNeverAlarmWhenSkippedOrScaledButDoWhenIgnored) {
  const AlignedSegment clean = testing::synthetic_drive(noisy(1));
  ASSERT_EQ(std::count(clean.gap.begin(), clean.gap.end(), 1), 5);
  const DetectorInput input = clean_input(clean);
  StepResidualOptions skip, scale, as_is;
  scale.gap_policy = GapPolicy::scale_prediction;
  as_is.gap_policy = GapPolicy::as_is;
  // Threshold from another clean drive, whose gap steps are skipped.
  const double threshold =
      calibrate_threshold(step_residuals_m(clean_input(testing::synthetic_drive(noisy(2))), skip).cwiseAbs(),
                          parse_threshold_rule("max*1.5"));
  EXPECT_LT(threshold, 0.2);
  EXPECT_EQ(alarm_count(run_calibrated_detector(input, skip, threshold)), 0u);
  EXPECT_EQ(alarm_count(run_calibrated_detector(input, scale, threshold)), 0u);
  EXPECT_EQ(alarm_count(run_calibrated_detector(input, as_is, threshold)), 5u);
  EXPECT_EQ(alarm_count(run_paper_detector(input, {})), 0u);
}

TEST(StepDetector, CusumCatchesSlowDriftTheStepThresholdMisses) {
  const AlignedSegment validation = testing::synthetic_drive(noisy(2));
  const AlignedSegment clean = testing::synthetic_drive(noisy(3));
  const StepResidualOptions steps;
  const CusumOptions cusum =
      calibrate_cusum({clean_input(validation)}, steps, parse_threshold_rule("percentile:80"),
                      parse_threshold_rule("max*1.5"));
  EXPECT_EQ(alarm_count(run_cusum_detector(clean_input(clean), cusum)), 0u);

  // 2 cm more per step
  ScenarioSpec spec = scenario(DriftParameters{.rate_mps = 0.2, .direction = DriftDirection::along}, 10.0);
  const SpoofedTrack fake = inject_attack(clean, spec, nullptr);
  const DetectorInput input = spoofed_input(clean, fake);
  const double step_threshold = calibrate_threshold(
      step_residuals_m(clean_input(validation), steps).cwiseAbs(), parse_threshold_rule("max*1.5"));
  const AttackDetection step = score_attack(clean.t_boot_s, clean.lat_deg, clean.lon_deg, fake,
                                            run_calibrated_detector(input, steps, step_threshold).alarm);
  const AttackDetection d = score_attack(clean.t_boot_s, clean.lat_deg, clean.lon_deg, fake,
                                         run_cusum_detector(input, cusum).alarm);
  EXPECT_TRUE(d.detected);
  EXPECT_LT(d.time_to_detect_s, 6.0);  // 4 s, 0.8 m off, with k = 1.9 cm and h = 9 cm
  // The per-step threshold sees the 2 cm/step excess only when noise adds to it: on this drive,
  // never.
  EXPECT_FALSE(step.detected) << "the step threshold alarmed after " << step.time_to_detect_s << " s";
  EXPECT_LT(d.offset_at_detection_m, 1.5);
}

struct MotionThresholds {
  double displacement_m, heading_deg;
};

MotionThresholds calibrate_motion(const AlignedSegment& validation, const MotionOptions& options) {
  const DetectorInput input = clean_input(validation);
  return {
      calibrate_threshold(run_displacement_detector(input, options, 0).score,
                          parse_threshold_rule("max*1.5")),
      calibrate_threshold(run_heading_detector(input, options, 0).score, parse_threshold_rule("max*1.5"))};
}

TEST(MotionDetector, GyroBiasAndSpeedScaleAreRecoveredFromATrustedStretch) {
  const DetectorInput input = clean_input(testing::synthetic_drive(noisy(4)));
  EXPECT_NEAR(estimate_gyro_bias_radps(input, {}, 0, 190), 5e-4, 1e-4);
  EXPECT_NEAR(fit_speed_scale(input, 0, 190), 1.0, 1e-3);
  // Whole drive, arc included: the gyro follows the arc, only the bias is left.
  EXPECT_NEAR(estimate_gyro_bias_radps(input, {}, 0, input.fix_count() - 1), 5e-4, 1e-4);
}

TEST(MotionDetector, CleanDriveWithArcAndGapsRaisesNoAlarm) {
  MotionOptions options;
  options.gyro_bias_radps =
      estimate_gyro_bias_radps(clean_input(testing::synthetic_drive(noisy(2))), options, 0, 190);
  const MotionThresholds thresholds = calibrate_motion(testing::synthetic_drive(noisy(2)), options);
  const DetectorInput input = clean_input(testing::synthetic_drive(noisy(5)));
  // Scores are in sigmas of the noise model: the clean maximum (x 1.5) stays within 4 sigma.
  EXPECT_LT(thresholds.displacement_m, 1.5 * 4.0);
  EXPECT_LT(thresholds.heading_deg, 1.5 * 4.0);
  EXPECT_EQ(alarm_count(run_displacement_detector(input, options, thresholds.displacement_m)), 0u);
  EXPECT_EQ(alarm_count(run_heading_detector(input, options, thresholds.heading_deg)), 0u);
}

TEST(MotionDetector, RotateAttackPassesPaperDetectorButDisplacementAndHeadingCatchIt) {
  const AlignedSegment clean = testing::synthetic_drive(noisy(6));
  ScenarioSpec spec = scenario(RotateParameters{.rate_degps = 5.0}, 10.0);
  const SpoofedTrack fake = inject_attack(clean, spec, nullptr);
  const DetectorInput input = spoofed_input(clean, fake);
  EXPECT_EQ(alarm_count(run_paper_detector(input, {})), 0u);

  MotionOptions options;
  options.gyro_bias_radps = 5e-4;
  const MotionThresholds thresholds = calibrate_motion(testing::synthetic_drive(noisy(2)), options);
  for (const DetectorOutput& out : {run_displacement_detector(input, options, thresholds.displacement_m),
                                    run_heading_detector(input, options, thresholds.heading_deg)}) {
    const AttackDetection d = score_attack(clean.t_boot_s, clean.lat_deg, clean.lon_deg, fake, out.alarm);
    EXPECT_TRUE(d.detected);
    EXPECT_LT(d.time_to_detect_s, 1.0);
    EXPECT_EQ(d.false_alarms_before_onset, 0u);
  }
}

TEST(MotionDetector, SteeringModelReplacesAMissingGyro) {
  AlignedSegment clean = testing::synthetic_drive(noisy(7));
  clean.gyro_down_radps.resize(0);
  MotionOptions options;
  const DetectorInput clean_in = clean_input(clean);
  ASSERT_FALSE(clean_in.has_gyro());
  const double threshold = calibrate_threshold(run_heading_detector(clean_input(clean), options, 0).score,
                                               parse_threshold_rule("max"));
  EXPECT_LT(threshold, 4.0);                                  // sigmas: the arc's 5.7 deg/s is followed
  ScenarioSpec spec = scenario(OvershootParameters{}, 19.5);  // straight on while the car takes the arc
  const SpoofedTrack fake = inject_attack(clean, spec, nullptr);
  const AttackDetection d =
      score_attack(clean.t_boot_s, clean.lat_deg, clean.lon_deg, fake,
                   run_heading_detector(spoofed_input(clean, fake), options, 1.5 * threshold).alarm);
  EXPECT_TRUE(d.detected);
  EXPECT_LT(d.time_to_detect_s, 2.0);
}

TEST(MotionDetector, StopAttackIsCaughtByDisplacementOnceTheFakeHasSlowedAndWhileItStandsStill) {
  const AlignedSegment clean = testing::synthetic_drive(noisy(8));
  ScenarioSpec spec = scenario(StopParameters{}, 10.0);  // 3 m/s^2 down to standstill, then held
  const SpoofedTrack fake = inject_attack(clean, spec, nullptr);
  MotionOptions options;
  options.gyro_bias_radps = 5e-4;
  const MotionThresholds thresholds = calibrate_motion(testing::synthetic_drive(noisy(2)), options);
  const DetectorOutput out =
      run_displacement_detector(spoofed_input(clean, fake), options, thresholds.displacement_m);
  const AttackDetection d = score_attack(clean.t_boot_s, clean.lat_deg, clean.lon_deg, fake, out.alarm);
  EXPECT_TRUE(d.detected);
  EXPECT_LT(d.time_to_detect_s,
            1.0);  // 0.5 s: by then the fake is about 0.4 m (3 m/s^2 x 0.5 s^2 / 2) behind
  // The fake stands still from about 4 s after the onset (12-14 m/s at 3 m/s^2).
  EXPECT_EQ(fake.speed_mps[fake.onset_fix + 200], 0.0);
  EXPECT_EQ(out.alarm[fake.onset_fix + 200], 1);
}

TEST(MotionDetector, FreezeAttackIsCaughtByDisplacementAtOnceAndWhileTheFakeStandsStill) {
  const AlignedSegment clean = testing::synthetic_drive(noisy(8));
  ScenarioSpec spec = scenario(FreezeParameters{}, 10.0);
  const SpoofedTrack fake = inject_attack(clean, spec, nullptr);
  MotionOptions options;
  options.gyro_bias_radps = 5e-4;
  const MotionThresholds thresholds = calibrate_motion(testing::synthetic_drive(noisy(2)), options);
  const DetectorOutput out =
      run_displacement_detector(spoofed_input(clean, fake), options, thresholds.displacement_m);
  const AttackDetection d = score_attack(clean.t_boot_s, clean.lat_deg, clean.lon_deg, fake, out.alarm);
  EXPECT_TRUE(d.detected);
  EXPECT_LT(d.time_to_detect_s, 0.15);
  // Still alarming long after the onset, when no GNSS course exists any more.
  EXPECT_EQ(out.alarm[fake.onset_fix + 200], 1);
}

}  // namespace
}  // namespace gnssguard
