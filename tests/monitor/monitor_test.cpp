// The consistency monitor on simulated drives with known noise: its normalised innovations are
// N(0, 1), its windowed NIS has the chi-square tail it claims, a 0.1 m/s drift is caught, and the
// batch run is the streaming run.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/detectors/monitor/drive_monitor.hpp"
#include "detection/detectors/monitor/drive_noise.hpp"
#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "detection/registry/detector_spec.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"
#include "monitor/simulated_drive.hpp"
#include "stats/cusum_run_length.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

MonitorOptions matched_options(const testing::SimulatedDriveOptions& drive) {
  MonitorOptions options;
  options.noise.position_white_m = drive.position_white_m;
  options.noise.position_walk_m2ps = drive.position_walk_m2ps;
  options.noise.speed_scale_error = 0.02;      // the initial scale (1) is 1 % off
  options.noise.gyro_bias_error_radps = 3e-3;  // the initial bias (0) is 2e-3 off
  options.noise.gyro_noise_rad_per_sqrt_s = 1e-4;
  options.noise.gyro_scale_error = 0.0;
  options.can_latency_variation_s = 0.0;  // the simulated CAN's delay is constant
  options.thresholds = monitor_thresholds_for_rate(options, 1.0, 10.0);
  return options;
}

struct Moments {
  double mean_nis = 0, along_variance = 0, cross_variance = 0, along_mean = 0;
  std::size_t count = 0;
};

Moments innovation_moments(const std::vector<MonitorScore>& scores) {
  Moments m;
  for (const MonitorScore& s : scores) {
    if (!s.evaluated) continue;
    m.mean_nis += s.nis;
    m.along_mean += s.whitened.x();
    m.along_variance += s.whitened.x() * s.whitened.x();
    m.cross_variance += s.whitened.y() * s.whitened.y();
    ++m.count;
  }
  const double n = static_cast<double>(m.count);
  m.mean_nis /= n, m.along_mean /= n, m.along_variance /= n, m.cross_variance /= n;
  return m;
}

/// Streams a drive into a monitor as run_monitor does: each fix's CAN speed and gyro at its time, then the
/// fix.
template <class Monitor>
void push_drive(Monitor& monitor, const DetectorInput& input) {
  double t = 0.0;
  for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
    if (i > 0) t += input.dt_s[i - 1];
    monitor.push_speed(t, input.can_speed_mps[i]);
    monitor.push_heading_rate(t, input.gyro_down_radps[i]);
    monitor.push_fix(t, input.lat_deg[i], input.lon_deg[i]);
  }
}

TEST(ConsistencyMonitor, NormalisedInnovationsHaveUnitVarianceOnStraightAndTurningDrives) {
  for (const bool turning : {false, true}) {
    testing::SimulatedDriveOptions drive;
    drive.turning = turning;
    drive.seed = turning ? 11 : 12;
    MonitorOptions options = matched_options(drive);
    options.gyro_wobble_candidates_radps.clear();  // the matched noise, not a bank's overbound
    options.gyro_scale_error_candidates.clear();
    const std::vector<MonitorScore> scores = run_monitor(testing::simulated_drive(drive), options, {});
    const Moments m = innovation_moments(scores);
    ASSERT_GT(m.count,
              5800u);  // all but the first 18 s: initial course, noise choice (150 fixes), warm-up, window
    EXPECT_NEAR(m.along_variance, 1.0, 0.06) << "turning " << turning;
    EXPECT_NEAR(m.cross_variance, 1.0, 0.06) << "turning " << turning;
    EXPECT_NEAR(m.mean_nis, 2.0, 0.1) << "turning " << turning;
    EXPECT_NEAR(m.along_mean, 0.0, 0.05) << "turning " << turning;
  }
}

TEST(ConsistencyMonitor, WindowedNisExceedsItsClippedQuantileAtTheClaimedRate) {
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 3600.0;
  drive.seed = 21;
  MonitorOptions options = matched_options(drive);
  constexpr double kTail = 0.01;
  const double quantile =
      clipped_chi_square_sum_quantile(2 * options.nis_window_fixes, options.window_clip_sigma, kTail);
  const std::vector<MonitorScore> scores = run_monitor(testing::simulated_drive(drive), options, {});
  double exceed = 0, evaluated = 0;
  for (const MonitorScore& s : scores) {
    if (!s.evaluated) continue;
    ++evaluated;
    exceed += s.windowed_nis > quantile;
  }
  // 36 000 overlapping windows are about 3 600 independent ones: 1 % +- 0.5 % covers 3 sigma.
  EXPECT_NEAR(exceed / evaluated, kTail, 0.005);
}

TEST(MonitorOptions, ValidateNamesTheFieldAndTheManifestKeyWhereItHasOne) {
  const auto message = [](const MonitorOptions& options) {
    try {
      options.validate();
    } catch (const std::logic_error& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  MonitorOptions window;
  window.nis_window_fixes = 0;
  EXPECT_EQ(message(window), "MonitorOptions::nis_window_fixes: expected >= 1, got 0");
  MonitorOptions drift;
  drift.cusum_drift_k = 0.0;
  EXPECT_EQ(message(drift),
            "MonitorOptions::cusum_drift_k (detect.monitor_cusum_drift_k): expected > 0, got 0");
  MonitorOptions candidates;
  candidates.gyro_wobble_correlation_candidates_s = {0.5, -1.0};
  EXPECT_EQ(message(candidates),
            "MonitorOptions::gyro_wobble_correlation_candidates_s: expected > 0, got -1");
  EXPECT_EQ(message(MonitorOptions{}), "no error");
  EXPECT_THROW(ConsistencyMonitor{window}, std::logic_error);
}

TEST(ConsistencyMonitor, DesignedThresholdsFollowTheClippedNullsAndChiSquareAndSiegmundWithoutClips) {
  MonitorOptions options;
  const MonitorThresholds t = monitor_thresholds_for_rate(options, 2.0, 10.0);
  EXPECT_DOUBLE_EQ(t.windowed_nis,
                   clipped_chi_square_sum_quantile(20, options.window_clip_sigma, 1.0 / 36000.0));
  EXPECT_NEAR(clipped_cusum_average_run_length(options.cusum_drift_k, options.cusum_clip_sigma, t.cusum),
              36000.0 * 4.0, 36000.0 * 4.0 * 0.1);  // the chain jumps by a few % as cells cross the atoms
  MonitorOptions plain = options;  // without the clips: chi-square and (nearly) Siegmund's Gaussian formula
  plain.window_clip_sigma = plain.cusum_clip_sigma = INFINITY;
  const MonitorThresholds p = monitor_thresholds_for_rate(plain, 2.0, 10.0);
  EXPECT_NEAR(p.windowed_nis, chi_square_upper_quantile(1.0 / 36000.0, 20.0), 1e-9);
  EXPECT_NEAR(p.cusum, cusum_threshold_for_run_length(plain.cusum_drift_k, 36000.0 * 4.0), 0.1);
  EXPECT_EQ(t.designed_per_hour, 2.0);
  EXPECT_EQ(t.designed_fix_rate_hz, 10.0);
  EXPECT_THROW(monitor_thresholds_for_rate(options, 0.0, 10.0), ConfigError);
}

int alarm_events(const std::vector<std::uint8_t>& alarm) {
  int events = 0;
  for (std::size_t i = 0; i < alarm.size(); ++i) events += alarm[i] && (i == 0 || !alarm[i - 1]) ? 1 : 0;
  return events;
}

TEST(ConsistencyMonitor, CleanDrivesAtADesignedRateOfOnePerHourRaiseAtMostFourAlarmsInAnHour) {
  // Six 10-minute drives: 1 event expected; more than 4 has probability 0.004 at the design.
  int events = 0;
  for (std::uint64_t seed = 31; seed < 37; ++seed) {
    testing::SimulatedDriveOptions drive;
    drive.seed = seed;
    events +=
        alarm_events(run_monitor_detector(testing::simulated_drive(drive), matched_options(drive), {}).alarm);
  }
  EXPECT_LE(events, 4);
  RecordProperty("alarm_events_per_hour", events);
}

TEST(ConsistencyMonitor, DriftOfTenCentimetresPerSecondIsCaughtBeforeTheFakeIsOneMetreOff) {
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 120.0;
  drive.seed = 41;
  drive.drift_mps = 0.1;
  drive.drift_onset_s = 60.0;
  const DetectorOutput out =
      run_monitor_detector(testing::simulated_drive(drive), matched_options(drive), {});
  Eigen::Index first_alarm = -1;
  for (std::size_t i = 0; i < out.alarm.size() && first_alarm < 0; ++i) {
    if (out.alarm[i]) first_alarm = static_cast<Eigen::Index>(i);
  }
  ASSERT_GE(first_alarm, 0) << "the drift was never caught";
  const double offset_m = 0.1 * (static_cast<double>(first_alarm) * 0.1 - 60.0);
  EXPECT_GT(offset_m, 0.0) << "alarm before the onset";
  EXPECT_LT(offset_m, 1.0);
  RecordProperty("offset_at_detection_m", std::to_string(offset_m));
}

TEST(ConsistencyMonitor, BatchScoresAreTheStreamingScores) {
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 60.0;
  const DetectorInput input = testing::simulated_drive(drive);
  const MonitorOptions options = matched_options(drive);
  const std::vector<MonitorScore> batch = run_monitor(input, options, {});
  const DetectorOutput detector = run_monitor_detector(input, options, {});
  DriveMonitor streaming(options);
  double t = 0.0;
  for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
    if (i > 0) t += input.dt_s[i - 1];
    streaming.push_heading_rate(t, input.gyro_down_radps[i]);  // the other order than run_monitor's
    streaming.push_speed(t, input.can_speed_mps[i]);
    const MonitorScore s = streaming.push_fix(t, input.lat_deg[i], input.lon_deg[i]);
    const auto k = static_cast<std::size_t>(i);
    ASSERT_EQ(s.evaluated, batch[k].evaluated) << "fix " << i;
    EXPECT_EQ(s.nis, batch[k].nis) << "fix " << i;
    EXPECT_EQ(s.score, batch[k].score) << "fix " << i;
    if (s.evaluated) {
      EXPECT_EQ(s.score, detector.score[i]) << "fix " << i;
    }
  }
}

TEST(DriveMonitor, AWobblingPhoneGyroIsGivenItsOwnWobbleAndRaisesAtMostOneAlarmInTenMinutes) {
  // The transfer test car's gyro (docs/synthetic-data.md): 15 % low, 0.02 rad/s white per sample and
  // a 0.045 rad/s wobble of 1 s correlation, against options fitted on a car whose gyro has neither.
  testing::SimulatedDriveOptions drive;
  drive.seed = 51;
  drive.gyro_scale = 0.85;
  drive.gyro_noise_radps = 0.02;
  drive.gyro_wobble_radps = 0.045;
  const DetectorInput input = testing::simulated_drive(drive);
  const MonitorOptions options = matched_options(drive);
  DriveMonitor monitor(options);
  push_drive(monitor, input);
  ASSERT_EQ(monitor.candidate_count(), 1u);
  EXPECT_GE(monitor.chosen_options().gyro_wobble_radps, 0.02);
  EXPECT_LE(alarm_events(run_monitor_detector(input, options, {}).alarm), 1);
  MonitorOptions fitted_only = options;  // the training car's noise, no choice per drive
  fitted_only.gyro_wobble_candidates_radps.clear();
  fitted_only.gyro_scale_error_candidates.clear();
  const Moments chosen = innovation_moments(run_monitor(input, options, {}));
  const Moments fitted = innovation_moments(run_monitor(input, fitted_only, {}));
  EXPECT_NEAR(chosen.mean_nis, 2.0, 0.5) << "its innovations are as large as its own covariance says";
  EXPECT_GT(fitted.mean_nis, 20.0)
      << "with the training car's noise the filter is far off (in alarm throughout)";
}

TEST(ConsistencyMonitor, ACarStandingStillDoesNotTurnWhateverTheGyroSays) {
  MonitorOptions options;
  ConsistencyMonitor monitor(options);
  const EnuFrame frame(Geodetic{{37.4, -122.1}, 0.0});
  double north = 0.0;
  for (int i = 0; i <= 30; ++i) {  // 3 s north at 10 m/s: the filter takes its course
    const double t = 0.1 * i;
    monitor.push_speed(t, 10.0);
    monitor.push_heading_rate(t, 0.0);
    north = 10.0 * t;
    const Geodetic fix = frame.geodetic_from_enu({0.0, north, 0.0});
    monitor.push_fix(t, fix.lat_deg, fix.lon_deg);
  }
  ASSERT_TRUE(monitor.initialised());
  const double heading_before = monitor.state()[2];
  for (int i = 31; i <= 230; ++i) {  // 20 s standing, the gyro wobbling by 0.1 rad/s
    const double t = 0.1 * i;
    monitor.push_speed(t, 0.0);
    monitor.push_heading_rate(t, 0.1);
    const Geodetic fix = frame.geodetic_from_enu({0.0, north, 0.0});
    monitor.push_fix(t, fix.lat_deg, fix.lon_deg);
  }
  EXPECT_NEAR(monitor.state()[2], heading_before,
              0.006);  // 0.005 in the step the car stops in; 2 rad without the rule
}

TEST(ConsistencyMonitor, AFixThatStandsWhileTheWheelsDriveThreeMetresIsAnAlarmBeforeAnyCourse) {
  MonitorOptions options;
  ConsistencyMonitor monitor(options);
  const EnuFrame frame(Geodetic{{37.4, -122.1}, 0.0});
  const Geodetic fix = frame.geodetic_from_enu({0.0, 0.0, 0.0});
  double first_alarm_s = -1.0;
  for (int i = 0; i <= 40; ++i) {  // 4 s: standing for 1 s, then 2 m/s with the fix frozen
    const double t = 0.1 * i;
    monitor.push_speed(t, t < 1.0 ? 0.0 : 2.0);
    monitor.push_heading_rate(t, 0.0);
    const MonitorScore score = monitor.push_fix(t, fix.lat_deg, fix.lon_deg);
    if (t < 1.0) {
      EXPECT_FALSE(score.alarm) << "a standing car's unmoved fix is no alarm, t = " << t;
    }
    if (score.alarm && first_alarm_s < 0) first_alarm_s = t;
  }
  EXPECT_FALSE(monitor.initialised());
  EXPECT_NEAR(first_alarm_s, 1.0 + 3.0 / 2.0, 0.15) << "at 3 m of CAN distance";
}

TEST(ConsistencyMonitor, CanSpeedLatencyIsLearntAsAState) {
  testing::SimulatedDriveOptions drive;
  drive.seed = 61;
  drive.can_latency_s = 0.15;
  const DetectorInput input = testing::simulated_drive(drive);
  ConsistencyMonitor monitor(matched_options(drive));
  push_drive(monitor, input);
  EXPECT_NEAR(monitor.state()[8], 0.15, 0.05);
}

TEST(ConsistencyMonitor, SamplesBetweenFixesArePropagatedThrough) {
  // Speed pushed at 100 Hz between 10 Hz fixes reaches the same state as the fix-time samples
  // when it is the same linear ramp.
  MonitorOptions options;
  ConsistencyMonitor sparse(options), dense(options);
  for (ConsistencyMonitor* m : {&sparse, &dense}) m->push_heading_rate(0.0, 0.0);
  const EnuFrame frame(Geodetic{{37.4, -122.1}, 0.0});
  for (int i = 0; i <= 30; ++i) {
    const double t = 0.1 * i;
    sparse.push_speed(t, 10.0 + t);
    for (int k = 9; k >= 0 && i > 0; --k) dense.push_speed(t - 0.01 * k, 10.0 + t - 0.01 * k);
    if (i == 0) dense.push_speed(t, 10.0);
    const Geodetic fix = frame.geodetic_from_enu({0.0, 10.0 * t + 0.5 * t * t, 0.0});
    sparse.push_fix(t, fix.lat_deg, fix.lon_deg);
    dense.push_fix(t, fix.lat_deg, fix.lon_deg);
  }
  ASSERT_TRUE(sparse.initialised());
  EXPECT_NEAR(dense.state()[1], sparse.state()[1], 1e-6);
  EXPECT_THROW(dense.push_speed(1.0, 0.0), DataError);
}

}  // namespace
}  // namespace gnssguard

namespace gnssguard {
namespace {

TEST(MonitorDetectorRow, ManifestNameMonitorBuildsAMonitorSpecThatRunDetectorDispatches) {
  DetectOptions options;
  options.detectors = {"monitor"};
  options.thresholds.false_alarms_per_hour = 2.0;
  std::vector<DetectorSpec> specs = detector_specs(options, 0.0);
  ASSERT_EQ(specs.size(), 1u);
  EXPECT_EQ(specs[0].row, &detector_row("monitor"));
  EXPECT_FALSE(specs[0].uses_lstm());
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 60.0;
  specs[0].monitor = matched_options(drive);
  specs[0].threshold = 1.0;
  const DetectorInput input = testing::simulated_drive(drive);
  const DetectorOutput dispatched = run_detector(specs[0], input, options, {}, 0.0);
  const DetectorOutput direct = run_monitor_detector(input, specs[0].monitor, {}, 1.0);
  ASSERT_EQ(dispatched.score.size(), direct.score.size());
  for (Eigen::Index i = 0; i < direct.score.size(); ++i) {
    if (std::isfinite(direct.score[i])) {
      EXPECT_EQ(dispatched.score[i], direct.score[i]);
    }
  }
}

}  // namespace
}  // namespace gnssguard

namespace gnssguard {
namespace {

DetectorInput fixes_on(const Eigen::VectorXd& lat_deg, const Eigen::VectorXd& lon_deg) {
  DetectorInput input;
  input.lat_deg = lat_deg;
  input.lon_deg = lon_deg;
  return input;
}

TEST(DriveNoise, FixesWrittenWithSixDecimalsAddTheirQuantisationVariance) {
  Eigen::VectorXd lat(200), lon(200);
  for (Eigen::Index i = 0; i < lat.size(); ++i) {
    lat[i] = std::round((37.4 + 1e-5 * static_cast<double>(i)) * 1e6) / 1e6;
    lon[i] = std::round((-122.1 + 7e-6 * static_cast<double>(i)) * 1e6) / 1e6;
  }
  const DriveNoise drive = measure_drive_noise(fixes_on(lat, lon));
  EXPECT_DOUBLE_EQ(drive.quantisation_step_deg, 1e-6);
  EXPECT_NEAR(drive.quantisation_sigma_m, 0.11132 / std::sqrt(12.0), 1e-4);
  MonitorOptions options;
  options.noise.position_white_m = 0.002;
  EXPECT_NEAR(options_for_drive(options, drive).noise.position_white_m,
              std::hypot(0.002, 0.11132 / std::sqrt(12.0)), 1e-6);
}

TEST(DriveNoise, UnquantisedFixesKeepTheFittedNoise) {
  Eigen::VectorXd lat(200), lon(200);
  for (Eigen::Index i = 0; i < lat.size(); ++i)
    lat[i] = 37.4 + 1.234567e-5 * static_cast<double>(i) + 3.1e-9,
    lon[i] = -122.1 + 7.654321e-6 * static_cast<double>(i);
  const DriveNoise drive = measure_drive_noise(fixes_on(lat, lon));
  EXPECT_EQ(drive.quantisation_step_deg, 0.0);
  MonitorOptions options;
  options.noise.position_white_m = 0.002;
  EXPECT_DOUBLE_EQ(options_for_drive(options, drive).noise.position_white_m, 0.002);
}

TEST(DriveNoise, ASpooferLeavingOrCoarseningTheGridAfterTheFirstFixesChangesNothing) {
  Eigen::VectorXd lat(300), lon(300);
  for (Eigen::Index i = 0; i < lat.size(); ++i) {
    lat[i] = std::round((37.4 + 1e-5 * static_cast<double>(i)) * 1e6) / 1e6;
    lon[i] = std::round((-122.1 + 7e-6 * static_cast<double>(i)) * 1e6) / 1e6;
    if (i >= 150) lat[i] += 1.3e-7;  // the fake, off the grid
  }
  EXPECT_DOUBLE_EQ(measure_drive_noise(fixes_on(lat, lon)).quantisation_step_deg, 1e-6);
  for (Eigen::Index i = 0; i < lat.size(); ++i)
    lat[i] = std::round(lat[i] * 1e4) / 1e4, lon[i] = std::round(lon[i] * 1e4) / 1e4;
  EXPECT_DOUBLE_EQ(measure_drive_noise(fixes_on(lat, lon)).quantisation_step_deg,
                   1e-6);  // coarser grids are capped at 1e-6 deg
}

}  // namespace
}  // namespace gnssguard

// Robust innovations, the learnt R, the receiver's update pattern and the per-sample heading-rate
// noise (docs/noise-models.md, "Robust innovations" and "The receiver's update pattern").
namespace gnssguard {
namespace {

/// Unit-variance components: N(0, 1), or Student-t with 4 degrees of freedom divided by sqrt(2).
struct Components {
  bool heavy = false;
  std::mt19937_64 engine{7};
  std::normal_distribution<double> normal{0.0, 1.0};
  std::student_t_distribution<double> student{4.0};
  double next() { return heavy ? student(engine) / std::sqrt(2.0) : normal(engine); }
};

TEST(RobustStatistics, ClippedCusumRunsTheDesignedLengthOnGaussianAndHeavyTailedComponents) {
  MonitorOptions options;  // k = 1, clip 2.5
  constexpr double kDesignedRunLength = 2000.0;
  const double h = clipped_cusum_threshold_for_run_length(options.cusum_drift_k, options.cusum_clip_sigma,
                                                          kDesignedRunLength);
  const double gaussian_h = cusum_threshold_for_run_length(options.cusum_drift_k, kDesignedRunLength);
  EXPECT_LT(h, gaussian_h);  // the clipped walk's lighter tail crosses less often
  EXPECT_NEAR(
      clipped_cusum_average_run_length(options.cusum_drift_k, INFINITY, gaussian_h) / kDesignedRunLength, 1.0,
      0.1)
      << "unclipped, the Markov chain agrees with Siegmund's formula";
  const double sd = clipped_normal_sd(options.cusum_clip_sigma);
  EXPECT_NEAR(sd, 0.98869, 1e-4);
  EXPECT_EQ(clipped_normal_sd(INFINITY), 1.0);
  for (const bool heavy : {false, true}) {
    Components z;
    z.heavy = heavy;
    double s = 0.0, alarms = 0.0;
    constexpr int kSamples = 2'000'000;
    for (int i = 0; i < kSamples; ++i) {
      s = clipped_cusum_step(s, z.next(), options.cusum_clip_sigma, sd, options.cusum_drift_k);
      if (s > h) ++alarms, s = 0.0;
    }
    const double run_length = kSamples / alarms;  // about 1000 alarms: +-3 % sampling
    RecordProperty(heavy ? "t4_run_length" : "gaussian_run_length", std::to_string(run_length));
    if (heavy) {  // the clipped body of t4 is narrower than N(0, 1)'s: fewer alarms, never more
      EXPECT_GT(run_length, 0.9 * kDesignedRunLength);
    } else {
      EXPECT_NEAR(run_length / kDesignedRunLength, 1.0, 0.15);
    }
    // Unclipped, one t4 component in a hundred is beyond 2.5 sigma and kicks the CUSUM by up to 7 sigma:
    // the plain CUSUM's run length on the same components is far shorter.
    if (heavy) {
      Components raw;
      raw.heavy = true;
      double plain = 0.0, plain_alarms = 0.0;
      for (int i = 0; i < kSamples; ++i) {
        plain = clipped_cusum_step(plain, raw.next(), INFINITY, 1.0, options.cusum_drift_k);
        if (plain > gaussian_h) ++plain_alarms, plain = 0.0;
      }
      EXPECT_LT(kSamples / plain_alarms, 0.8 * run_length);
    }
  }
}

TEST(RobustStatistics, ClippedWindowExceedsItsSaddlepointQuantileAtItsTailOnGaussianAndLessOnHeavyTails) {
  MonitorOptions options;  // window 10 fixes, components clipped at 2.5 sigma
  constexpr double kTail = 1e-3;
  const int components = 2 * options.nis_window_fixes;
  const double quantile = clipped_chi_square_sum_quantile(components, options.window_clip_sigma, kTail);
  const double chi_square = chi_square_upper_quantile(kTail, components);
  EXPECT_LT(quantile, chi_square);  // clipped sums are lighter-tailed
  EXPECT_NEAR(clipped_chi_square_sum_quantile(components, INFINITY, kTail), chi_square, 1e-9);
  EXPECT_NEAR(clipped_chi_square1_mean(options.window_clip_sigma),
              clipped_normal_sd(options.window_clip_sigma) * clipped_normal_sd(options.window_clip_sigma),
              1e-12);
  const double c2 = options.window_clip_sigma * options.window_clip_sigma;
  for (const bool heavy : {false, true}) {
    Components z;
    z.heavy = heavy;
    std::vector<double> ring(static_cast<std::size_t>(components), 0.0), raw_ring = ring;
    double exceed = 0.0, raw_exceed = 0.0, sum = 0.0, raw_sum = 0.0;
    constexpr int kFixes = 1'000'000;
    for (int i = 0; i < kFixes; ++i) {
      for (int j = 0; j < 2; ++j) {
        const auto at = static_cast<std::size_t>((2 * i + j) % components);
        const double v = z.next();
        sum -= ring[at], raw_sum -= raw_ring[at];
        raw_ring[at] = v * v, ring[at] = std::min(v * v, c2);
        sum += ring[at], raw_sum += raw_ring[at];
      }
      if (i >= options.nis_window_fixes) exceed += sum > quantile, raw_exceed += raw_sum > chi_square;
    }
    // 1e6 overlapping windows, about 1e5 independent ones: 1e-3 +- 3e-4 at 3 sigma.
    if (heavy) {
      EXPECT_LT(exceed / kFixes, kTail) << "a t4 tail clipped adds less than a Gaussian one";
      EXPECT_GT(raw_exceed / kFixes, 2.0 * kTail) << "unclipped, t4 fixes break the chi-square design";
    } else {
      EXPECT_NEAR(exceed / kFixes, kTail, 3e-4);
      EXPECT_NEAR(raw_exceed / kFixes, kTail, 3e-4);
    }
    RecordProperty(heavy ? "t4_window_tail" : "gaussian_window_tail", std::to_string(exceed / kFixes));
  }
}

}  // namespace
}  // namespace gnssguard

namespace gnssguard {
namespace {

int alarm_events_after(const std::vector<std::uint8_t>& alarm, std::size_t from) {
  int events = 0;
  for (std::size_t i = std::max<std::size_t>(from, 1); i < alarm.size(); ++i)
    events += alarm[i] && !alarm[i - 1];
  return events;
}

TEST(NoiseAdaptation, AReceiverNoisierThanTheFittedOneSettlesAndStopsAlarming) {
  // A straight drive whose receiver has 1.5 x the fitted white noise and 2.25 x its walk: without
  // adaptation the window sits near its threshold; with it, R's scale settles at 1.5 and later
  // minutes are quiet.
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 900.0;
  drive.seed = 71;
  drive.turning = false;
  MonitorOptions options = matched_options(drive);
  drive.position_white_m *= 1.5;
  drive.position_walk_m2ps *= 1.5 * 1.5;
  options.gyro_wobble_candidates_radps.clear();
  options.gyro_scale_error_candidates.clear();
  const DetectorInput input = testing::simulated_drive(drive);
  MonitorOptions fixed = options;
  fixed.noise_adaptation_time_s = 0.0;
  const std::size_t later = 4000;  // after 400 s: three time constants
  const int fixed_events = alarm_events_after(run_monitor_detector(input, fixed, {}).alarm, later);
  const std::vector<MonitorScore> adapted = run_monitor(input, options, {});
  const int adapted_events = alarm_events_after(run_monitor_detector(input, options, {}).alarm, later);
  RecordProperty("fixed_events", fixed_events);
  RecordProperty("adapted_events", adapted_events);
  EXPECT_GE(fixed_events, 5);
  EXPECT_LE(adapted_events, 1);
  EXPECT_GT(adapted.back().noise_scale, 1.3);
  EXPECT_LE(adapted.back().noise_scale, options.noise_scale_cap);
}

TEST(NoiseAdaptation, ASpooferWhoseFixesAreNoisyBuysAtMostTheCapAndHisCrossDriftIsStillCaught) {
  // The fake's fixes carry 3 x the fitted white noise for ten minutes (the monitor alarms on them
  // and, so frozen much of the time, learns far less than the cap of 2), then walk away at 0.5 m/s
  // across the track: caught before it is 3.5 m off.
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 660.0;
  drive.seed = 72;
  drive.turning = false;  // heading 0.3 rad: the drift east is mostly across the track
  MonitorOptions options = matched_options(drive);
  options.gyro_wobble_candidates_radps.clear();
  options.gyro_scale_error_candidates.clear();
  drive.position_white_m *= 3.0;
  drive.drift_mps = 0.5;
  drive.drift_onset_s = 600.0;
  const DetectorInput input = testing::simulated_drive(drive);
  const std::vector<MonitorScore> scores = run_monitor(input, options, {});
  const auto onset = static_cast<std::size_t>(6000);
  EXPECT_GT(scores[onset].noise_scale, 1.0);
  EXPECT_LE(scores[onset].noise_scale, options.noise_scale_cap);
  RecordProperty("noise_scale_at_onset", std::to_string(scores[onset].noise_scale));
  std::size_t first = 0;
  for (std::size_t i = onset + 1; i < scores.size() && first == 0; ++i)
    if (scores[i].alarm) first = i;
  ASSERT_GT(first, 0u) << "the drift was never caught";
  const double offset_m = 0.5 * 0.1 * static_cast<double>(first - onset);
  RecordProperty("offset_at_detection_m", std::to_string(offset_m));
  EXPECT_LT(offset_m, 3.5);
}

TEST(ConsistencyMonitor, AHeadingRateSigmaOfZeroIsTheTwoArgumentFormAndALargerOneWidensTheHeading) {
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 30.0;
  const DetectorInput input = testing::simulated_drive(drive);
  const MonitorOptions options = matched_options(drive);
  const auto run = [&](double sigma, bool three_arguments) {
    ConsistencyMonitor monitor(options);
    double t = 0.0;
    for (Eigen::Index i = 0; i < input.fix_count(); ++i) {
      if (i > 0) t += input.dt_s[i - 1];
      monitor.push_speed(t, input.can_speed_mps[i]);
      if (three_arguments) {
        monitor.push_heading_rate(t, input.gyro_down_radps[i], sigma);
      } else {
        monitor.push_heading_rate(t, input.gyro_down_radps[i]);
      }
      monitor.push_fix(t, input.lat_deg[i], input.lon_deg[i]);
    }
    return monitor.covariance()(2, 2);
  };
  EXPECT_EQ(run(0.0, true), run(0.0, false));
  EXPECT_GT(run(0.02, true), 1.5 * run(0.0, false));
}

TEST(DriveNoise, AFiveHertzReceiverGetsAWindowOfTheSameSecondsAndThresholdsAtItsOwnRate) {
  testing::SimulatedDriveOptions drive;
  drive.duration_s = 30.0;
  const DetectorInput ten = testing::simulated_drive(drive);
  DetectorInput five = ten;  // every other fix, a held one among them
  const Eigen::Index n = ten.fix_count() / 2;
  for (Eigen::VectorXd* v : {&five.lat_deg, &five.lon_deg, &five.can_speed_mps, &five.dt_s}) v->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    five.lat_deg[i] = ten.lat_deg[2 * i], five.lon_deg[i] = ten.lon_deg[2 * i];
    five.can_speed_mps[i] = ten.can_speed_mps[2 * i], five.dt_s[i] = 0.2;
  }
  five.lat_deg[31] = five.lat_deg[30], five.lon_deg[31] = five.lon_deg[30];
  const DriveNoise measured = measure_drive_noise(five);
  EXPECT_NEAR(measured.fix_interval_s, 0.2, 1e-12);
  EXPECT_NEAR(measured.fix_rate_hz, 5.0, 1e-9);
  EXPECT_EQ(measured.dropped_epoch_fraction, 0.0);
  EXPECT_EQ(measured.held_fix_run, 1);
  MonitorOptions options;
  options.thresholds = monitor_thresholds_for_rate(options, 1.0, 10.0);
  const MonitorOptions for_five = options_for_drive(options, measured);
  EXPECT_EQ(for_five.nis_window_fixes, 5);
  EXPECT_EQ(for_five.held_fixes_skipped, 0);  // read, not applied
  const MonitorThresholds expected = monitor_thresholds_for_rate(for_five, 1.0, 5.0);
  EXPECT_EQ(for_five.thresholds.windowed_nis, expected.windowed_nis);
  EXPECT_EQ(for_five.thresholds.cusum, expected.cusum);
  const MonitorOptions for_ten = options_for_drive(options, measure_drive_noise(ten));
  EXPECT_EQ(for_ten.nis_window_fixes, options.nis_window_fixes);  // the design's own rate: unchanged
  EXPECT_EQ(for_ten.thresholds.cusum, options.thresholds.cusum);
}

/// Straight north at 8 m/s, 2 m/s^2 up to 14 m/s at 60 s and down again at 100 s; CAN reads the
/// speed `can_delay_s` late; fixes at 10 Hz with 1 cm white noise.
DetectorInput accelerating_drive(double can_delay_s) {
  const auto speed = [](double t) {
    return 8.0 + std::clamp(2.0 * (t - 60.0), 0.0, 6.0) - std::clamp(2.0 * (t - 100.0), 0.0, 6.0);
  };
  std::mt19937_64 engine(81);
  std::normal_distribution<double> normal(0.0, 1.0);
  const EnuFrame frame(Geodetic{{37.4, -122.1}, 0.0});
  constexpr Eigen::Index kFixes = 1400;
  DetectorInput in;
  for (Eigen::VectorXd* v : {&in.t_boot_s, &in.dt_s, &in.lat_deg, &in.lon_deg, &in.can_speed_mps,
                             &in.gyro_down_radps, &in.steering_deg})
    v->setZero(kFixes);
  in.gap.assign(static_cast<std::size_t>(kFixes), 0);
  double north = 0.0;
  for (Eigen::Index i = 0; i < kFixes; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    const Geodetic fix = frame.geodetic_from_enu({0.01 * normal(engine), north + 0.01 * normal(engine), 0.0});
    in.t_boot_s[i] = t, in.dt_s[i] = i + 1 < kFixes ? 0.1 : NAN;
    in.lat_deg[i] = fix.lat_deg, in.lon_deg[i] = fix.lon_deg;
    in.can_speed_mps[i] = speed(t - can_delay_s);
    for (int k = 0; k < 100; ++k) north += 0.001 * speed(t + 0.001 * (k + 0.5));
  }
  in.gnss_step_m = gnss_step_distances_m(in.lat_deg, in.lon_deg);
  return in;
}

TEST(ConsistencyMonitor, ACanSpeedThatLagsInHardAccelerationIsNoAlarmWithTheDelaysVariation) {
  // 0.15 s late: unobservable at constant speed, 0.3 m/s off while the car accelerates at 2 m/s^2.
  testing::SimulatedDriveOptions drive;
  MonitorOptions options = matched_options(drive);
  options.gyro_wobble_candidates_radps.clear();
  options.gyro_scale_error_candidates.clear();
  options.can_latency_prior_sigma_s = 0.02;  // a training car whose CAN was on time
  const DetectorInput input = accelerating_drive(0.15);
  MonitorOptions constant = options;
  constant.can_latency_variation_s = 0.0;
  options.can_latency_variation_s = 0.1;
  const int without = alarm_events(run_monitor_detector(input, constant, {}).alarm);
  const int with = alarm_events(run_monitor_detector(input, options, {}).alarm);
  RecordProperty("events_without", without);
  RecordProperty("events_with", with);
  EXPECT_GE(without, 1);
  EXPECT_EQ(with, 0);
}

}  // namespace
}  // namespace gnssguard
