// Every noise model's floor (docs/noise-models.md, "Floors"): fitted on centimetre-clean fixes (a
// reference-grade receiver) the noise fit, the per-drive calibration and the monitor's fit return
// at least the floors, and a detector designed on such fixes does not alarm all over a drive of
// the same receiver with a few millimetres more multipath.
#include <gtest/gtest.h>

#include <cmath>

#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/detectors/monitor/monitor_fit.hpp"
#include "detection/detectors/motion/motion_detectors.hpp"
#include "detection/noise/drive_calibration.hpp"
#include "detection/noise/noise_fit.hpp"
#include "detection/signals/step_residuals.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"
#include "monitor/simulated_drive.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

using testing::simulated_drive;
using testing::SimulatedDriveOptions;

// A reference-grade receiver: half a millimetre of white noise, no walk; a car-grade gyro.
DetectorInput reference_grade_drive(double position_white_m, std::uint64_t seed) {
  SimulatedDriveOptions car;
  car.duration_s = 300.0;
  car.position_white_m = position_white_m;
  car.position_walk_m2ps = 0.0;
  car.gyro_bias_radps = 0.0;
  car.seed = seed;
  return simulated_drive(car);
}

MotionOptions fitted_motion(const DetectorInput& input) {
  MotionOptions motion;
  motion.speed_scale = fit_speed_scale(input, 0, input.fix_count() - 1);
  motion.gyro_bias_radps = estimate_gyro_bias_radps(input, motion, 0, input.fix_count() - 1);
  return motion;
}

void expect_at_or_above_the_floors(const NoiseModel& model) {
  EXPECT_GE(model.position_white_m, kPositionWhiteFloorM);
  EXPECT_GE(model.position_walk_m2ps, kPositionWalkFloorM2ps);
  EXPECT_GE(model.position_drift_mps, kPositionDriftFloorMps);
  EXPECT_GE(model.gyro_noise_rad_per_sqrt_s, kGyroNoiseFloorRadPerSqrtS);
}

TEST(NoiseFloor, AFitOnMillimetreCleanFixesReturnsTheFloorsNotItsTinySigmas) {
  const DetectorInput clean = reference_grade_drive(0.0005, 3);
  const NoiseFit fit = fit_noise_model({clean}, fitted_motion(clean));
  expect_at_or_above_the_floors(fit.model);
  EXPECT_EQ(fit.model.position_white_m, kPositionWhiteFloorM);  // the fit alone finds about 0.5 mm
  EXPECT_GE(step_residual_sigma_m(fit.model, 0.0, 0.1), std::sqrt(2.0) * kPositionWhiteFloorM);
}

TEST(NoiseFloor, TheFloorsLeaveANoisierFitAlone) {
  const NoiseModel noisy{0.02, 1e-3, 0.01, 0.003, 1e-3, 1e-3, 0.01, 0.0, 0.0, 0.3};
  const NoiseModel floored = at_noise_floor(noisy);
  EXPECT_EQ(floored.position_white_m, noisy.position_white_m);
  EXPECT_EQ(floored.position_walk_m2ps, noisy.position_walk_m2ps);
  EXPECT_EQ(floored.position_drift_mps, noisy.position_drift_mps);
  EXPECT_EQ(floored.gyro_noise_rad_per_sqrt_s, noisy.gyro_noise_rad_per_sqrt_s);
  EXPECT_EQ(floored.speed_scale_error, noisy.speed_scale_error);
}

TEST(NoiseFloor, PerDriveCalibrationAndTheMonitorFitKeepTheFloors) {
  const DetectorInput clean = reference_grade_drive(0.0005, 4);
  MotionOptions untrained;  // a training model that is itself below the floors
  untrained.noise = NoiseModel{0.0001, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3};
  const DriveCalibration drive = calibrate_on_segments({clean}, untrained, {});
  expect_at_or_above_the_floors(drive.motion.noise);
  EXPECT_GE(drive.motion.noise.timing_error_s, 0.005);  // CAN every 12 ms, fix times in whole ms
  const MonitorFit monitor = fit_monitor({clean}, untrained);
  expect_at_or_above_the_floors(monitor.options.noise);
}

// Step residuals against CAN x scale x dt, as the calibrated detector scores them.
Eigen::VectorXd step_z(DetectorInput input, const MotionOptions& motion) {
  input.predicted_step_m.resize(input.fix_count());
  for (Eigen::Index i = 0; i + 1 < input.fix_count(); ++i) {
    input.predicted_step_m[i] =
        motion.speed_scale * 0.5 * (input.can_speed_mps[i] + input.can_speed_mps[i + 1]) * input.dt_s[i];
  }
  input.predicted_step_m[input.fix_count() - 1] = NAN;
  StepResidualOptions steps;
  steps.noise = motion.noise;
  return scored_step_residuals(input, steps);
}

TEST(NoiseFloor, DetectorsDesignedOnCentimetreCleanFixesDoNotAlarmOnAFewMillimetresMore) {
  // Designed on the reference receiver's 0.5 mm; judged on the same car with 3 mm (still
  // centimetre-clean): without the floors the step sigma would be 4 times too small.
  const DetectorInput training = reference_grade_drive(0.0005, 5);
  const DetectorInput judged = reference_grade_drive(0.003, 6);
  MotionOptions motion = fitted_motion(training);
  motion.noise = fit_noise_model({training}, motion).model;

  // The step detector at 1 false alarm per hour of 10 Hz fixes (two-sided normal tail).
  const double step_threshold = normal_upper_quantile(0.5 / 36000.0);
  const Eigen::VectorXd z = step_z(judged, motion);
  int step_alarms = 0;
  for (double x : z) step_alarms += std::isfinite(x) && std::abs(x) > step_threshold ? 1 : 0;
  EXPECT_LE(step_alarms, 2) << "of " << z.size() << " fixes";
  // What the floor prevents: with the white noise the reference drive shows (0.5 mm), hundreds.
  MotionOptions unfloored = motion;
  unfloored.noise.position_white_m = 0.0005;
  const Eigen::VectorXd z_unfloored = step_z(judged, unfloored);
  int unfloored_alarms = 0;
  for (double x : z_unfloored) unfloored_alarms += std::isfinite(x) && std::abs(x) > step_threshold ? 1 : 0;
  EXPECT_GT(unfloored_alarms, 100);

  // The monitor, fitted on the reference drive, designed for 1 per hour.
  MonitorOptions monitor = fit_monitor({training}, motion).options;
  monitor.thresholds = monitor_thresholds_for_rate(monitor, 1.0, fix_rate_hz({training}));
  const DetectorOutput out = run_monitor_detector(judged, monitor, motion);
  int monitor_alarms = 0;
  for (std::size_t i = 0; i < out.alarm.size(); ++i) monitor_alarms += out.alarm[i] ? 1 : 0;
  EXPECT_LE(monitor_alarms, 5) << "alarmed fixes in 300 s";
  // With the reference drive's own 0.5 mm and no walk in place of the floors: thousands.
  MonitorOptions unfloored_monitor = monitor;
  unfloored_monitor.noise.position_white_m = 0.0005;
  unfloored_monitor.noise.position_walk_m2ps = unfloored_monitor.noise.position_drift_mps = 0.0;
  unfloored_monitor.thresholds = monitor_thresholds_for_rate(unfloored_monitor, 1.0, fix_rate_hz({training}));
  const DetectorOutput overconfident = run_monitor_detector(judged, unfloored_monitor, motion);
  int overconfident_alarms = 0;
  for (std::uint8_t alarm : overconfident.alarm) overconfident_alarms += alarm ? 1 : 0;
  EXPECT_GT(overconfident_alarms, 100);
}

}  // namespace
}  // namespace gnssguard
