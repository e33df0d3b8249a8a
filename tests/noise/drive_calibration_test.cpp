// Per-drive learning of the motion and step detectors' constants: the CAN latency and scale it
// finds, the null check, what a route's first segment leaves unscored, and that a car noisier than
// the training car keeps a designed threshold only with it.
#include "detection/noise/drive_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "detection/detectors/motion/motion_detectors.hpp"
#include "detection/evaluation/clean_drives.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "detection/noise/noise_fit.hpp"
#include "detection/registry/detector_spec.hpp"
#include "detection/thresholds/designed_threshold.hpp"
#include "monitor/simulated_drive.hpp"

namespace gnssguard {
namespace {

using testing::simulated_drive;
using testing::SimulatedDriveOptions;

TEST(DriveCalibration, ReadLaterShiftsAColumnByTheLatencyAndHoldsItsEnds) {
  Eigen::VectorXd t_s(11), value(11);
  for (int i = 0; i <= 10; ++i) t_s[i] = 0.1 * i, value[i] = 10.0 * 0.1 * i;
  const Eigen::VectorXd later = read_later(t_s, value, 0.25), earlier = read_later(t_s, value, -0.25);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_NEAR(later[i], 10.0 * std::min(t_s[i] + 0.25, 1.0), 1e-9) << i;
    EXPECT_NEAR(earlier[i], 10.0 * std::max(t_s[i] - 0.25, 0.0), 1e-9) << i;
  }
}

TEST(DriveCalibration, LearnsTheCanLatencyAndScaleOfTheDrive) {
  SimulatedDriveOptions car;
  car.duration_s = 120.0;
  car.can_latency_s = 0.14;
  car.can_reads = 0.985;
  const DriveCalibration drive = calibrate_on_segments({simulated_drive(car)}, MotionOptions{}, {});
  EXPECT_NEAR(drive.can_latency_s, 0.14, 0.021);
  EXPECT_NEAR(drive.motion.speed_scale, 1.0 / 0.985, 2e-3);
  EXPECT_EQ(drive.first_scored_fix, 0);
}

TEST(DriveCalibration, NoLearntNoiseParameterIsBelowTheTrainingCars) {
  MotionOptions training;
  training.noise.position_white_m = 0.2;
  training.noise.gyro_scale_error = 0.3;
  SimulatedDriveOptions quiet;
  quiet.duration_s = 120.0;
  const DriveCalibration drive = calibrate_on_segments({simulated_drive(quiet)}, training, {});
  EXPECT_GE(drive.motion.noise.position_white_m, 0.2);
  EXPECT_GE(drive.motion.noise.gyro_scale_error, 0.3);
}

TEST(DriveCalibration, TheNullCheckScalesUpADetectorWhoseLearningDrivingHasOutliers) {
  SimulatedDriveOptions car;
  car.duration_s = 120.0;
  const DetectorInput clean = simulated_drive(car);
  const DriveCalibration gaussian = calibrate_on_segments({clean}, MotionOptions{}, {});
  EXPECT_LT(gaussian.sigma_scale.displacement, 1.3);
  DetectorInput outliers = clean;
  for (Eigen::Index i = 200; i < outliers.fix_count(); i += 300)
    outliers.lat_deg[i] += 1.0 / 111'000.0;  // 1 m north
  outliers.gnss_step_m = gnss_step_distances_m(outliers.lat_deg, outliers.lon_deg);
  const DriveCalibration heavy = calibrate_on_segments({outliers}, MotionOptions{}, {});
  EXPECT_GT(heavy.sigma_scale.displacement, 2.0 * gaussian.sigma_scale.displacement);
}

TEST(DriveCalibration, ARoutesFirstSegmentScoresNothingOfItsLearningStretch) {
  DetectOptions options = DetectOptions::from_manifest(
      Manifest::parse("[detect]\nnoise_learning = \"drive\"\n", "m.toml").section("detect"));
  SimulatedDriveOptions car;
  car.duration_s = 60.0;
  const DetectorInput input = simulated_drive(car);
  DetectorSpec spec;
  spec.id = "displacement";
  spec.row = &detector_row("displacement");
  spec.units = "sigma";
  spec.threshold = 5.0;
  const DetectorOutput first = run_detector(spec, input, options, MotionOptions{}, 0.0);
  ASSERT_GT(first.first_scored_fix, 290);  // 30 s of moving driving at 10 Hz
  ASSERT_LT(first.first_scored_fix, input.fix_count());
  for (Eigen::Index i = 0; i < first.first_scored_fix; ++i) ASSERT_TRUE(std::isnan(first.score[i])) << i;
  EXPECT_TRUE(std::isfinite(first.score[first.first_scored_fix + 20]));
  // A later segment of the drive scores from its first window on, with what the earlier learnt.
  const DriveCalibration learnt =
      calibrate_on_segments({input}, MotionOptions{}, drive_learning_options(options));
  const DetectorOutput later = run_detector(spec, input, options, MotionOptions{}, 0.0, &learnt);
  EXPECT_EQ(later.first_scored_fix, 0);
  EXPECT_TRUE(std::isfinite(later.score[20]));
}

// The training car is quiet; the test car has 5x its position noise, CAN 60 ms late and 2 % low.
// At a threshold designed for 1 false alarm per hour, the training car's noise model raises alarms
// all through the test car's clean hour; with the model learnt on each drive's previous ten
// minutes the hour keeps to the design (Poisson: 4 or more events at 1 per hour is a 2 % chance).
TEST(DriveCalibration, ANoisierCarKeepsADesignedThresholdOnlyWithItsOwnNoise) {
  SimulatedDriveOptions quiet;
  quiet.duration_s = 600.0;
  MotionOptions training;
  const DetectorInput training_drive = simulated_drive(quiet);
  training.speed_scale = fit_speed_scale(training_drive, 0, training_drive.fix_count() - 1);
  training.gyro_bias_radps =
      estimate_gyro_bias_radps(training_drive, training, 0, training_drive.fix_count() - 1);
  training.noise = fit_noise_model({training_drive}, training).model;
  const double threshold = design_threshold({NullModel::chi, 2.0}, DesignInputs{}, "displacement");
  auto alarm_events = [](const DetectorOutput& out) {
    int events = 0;
    for (std::size_t i = 0; i < out.alarm.size(); ++i)
      events += out.alarm[i] && (i == 0 || !out.alarm[i - 1]);
    return events;
  };

  int training_events = 0, own_events = 0;
  for (std::uint64_t drive = 0; drive < 6;
       ++drive) {  // six ten-minute drives, each after ten minutes of learning
    SimulatedDriveOptions noisy = quiet;
    noisy.position_white_m = 0.05;
    noisy.can_latency_s = 0.06;
    noisy.can_reads = 0.98;
    noisy.seed = 2 + drive;
    const DetectorInput earlier = simulated_drive(noisy);
    noisy.seed = 102 + drive;
    const DetectorInput test = simulated_drive(noisy);
    training_events += alarm_events(run_displacement_detector(test, training, threshold));
    const DriveCalibration learnt = calibrate_on_segments({earlier}, training, {});
    MotionOptions own = learnt.motion;
    own.noise = scaled_noise(own.noise, learnt.sigma_scale.displacement);
    own_events += alarm_events(
        run_displacement_detector(with_can_latency_removed(test, learnt.can_latency_s), own, threshold));
  }
  EXPECT_GT(training_events, 50);
  EXPECT_LE(own_events, 3);
}

TEST(DriveCalibration, AChiDesignIsTheSquareRootOfTheChiSquareOne) {
  DesignInputs inputs;
  inputs.false_alarms_per_hour = 1.0;
  const double chi = design_threshold({NullModel::chi, 2.0}, inputs, "d");
  EXPECT_NEAR(chi * chi, design_threshold({NullModel::chi_square, 2.0}, inputs, "d"), 1e-9);
  // 1 per hour at 36 000 fixes per hour: P(chi_2 > x) = exp(-x^2 / 2) = 1 / 36 000.
  EXPECT_NEAR(chi, std::sqrt(2.0 * std::log(36000.0)), 1e-6);
}

TEST(DriveCalibration, ScaledNoiseScalesEverySigma) {
  NoiseModel m;
  m.position_white_m = 0.02;
  m.position_walk_m2ps = 1e-3;
  m.position_drift_mps = 0.01;
  m.speed_scale_error = 0.01;
  m.timing_error_s = 0.05;
  const NoiseModel twice = scaled_noise(m, 2.0);
  EXPECT_NEAR(step_residual_sigma_m(twice, 10.0, 0.1), 2.0 * step_residual_sigma_m(m, 10.0, 0.1), 1e-12);
  EXPECT_NEAR(heading_residual_sigma_rad(twice, 8.0, 9.0, 0.3, 1.0, 0.2),
              2.0 * heading_residual_sigma_rad(m, 8.0, 9.0, 0.3, 1.0, 0.2), 1e-12);
  EXPECT_NEAR(displacement_residual_sigma_m(twice, 10.0, 1.0, 0.3, 0.1, 2.0).along_m,
              2.0 * displacement_residual_sigma_m(m, 10.0, 1.0, 0.3, 0.1, 2.0).along_m, 1e-12);
}

TEST(DriveCalibration, TheTimingErrorWidensTheAlongTrackSigmaByItTimesTheSpeedChange) {
  NoiseModel m;
  m.timing_error_s = 0.1;
  const double still = displacement_residual_sigma_m(m, 10.0, 1.0, 0.3, 0.0, 0.0).along_m;
  const double braking = displacement_residual_sigma_m(m, 10.0, 1.0, 0.3, 0.0, -2.0).along_m;
  EXPECT_NEAR(braking * braking - still * still, 0.2 * 0.2, 1e-12);
}

TEST(DriveCalibration, ARouteIsItsSegmentFolderWithoutTheNumber) {
  EXPECT_EQ(route_of("/data/Chunk_1/b0c9d2329ad1606b|2018-08-02--08-34-47/12"),
            "/data/Chunk_1/b0c9d2329ad1606b|2018-08-02--08-34-47");
}

TEST(DriveCalibration, ManifestKeysAreCheckedAndDefaultToTheTrainingCar) {
  const DetectOptions defaults =
      DetectOptions::from_manifest(Manifest::parse("[detect]\n", "m.toml").section("detect"));
  EXPECT_EQ(defaults.learning.noise_learning, NoiseLearning::training);
  EXPECT_EQ(defaults.learning.drive_learning_segments, 10);
  EXPECT_THROW(DetectOptions::from_manifest(
                   Manifest::parse("[detect]\nnoise_learning = \"often\"\n", "m.toml").section("detect")),
               ConfigError);
  EXPECT_THROW(DetectOptions::from_manifest(
                   Manifest::parse("[detect]\ndrive_learning_segments = 0\n", "m.toml").section("detect")),
               ConfigError);
}

}  // namespace
}  // namespace gnssguard
