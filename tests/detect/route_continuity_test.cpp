// One monitor through a route's segments ([detect] monitor_continuity = "route"): the segments of a
// simulated clean drive, cut as align cuts a route (a fix lost at each boundary, the boot clock
// jittered by the fixes' logging), run as one drive and cut back into one output per segment.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "core/error.hpp"
#include "detection/evaluation/clean_drives.hpp"
#include "detection/evaluation/route_runs.hpp"
#include "detection/registry/detect_options.hpp"
#include "detection/registry/detector_spec.hpp"
#include "detection/signals/drive_concatenation.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"
#include "monitor/simulated_drive.hpp"

namespace gnssguard {
namespace {

constexpr double kSegmentS = 60.0;

/// Fixes [first, last] of `drive` as a segment of its own: its last step, like any drive's, is NaN.
DetectorInput stretch(const DetectorInput& drive, Eigen::Index first, Eigen::Index last) {
  const Eigen::Index n = last - first + 1;
  DetectorInput part;
  part.t_boot_s = drive.t_boot_s.segment(first, n);
  part.dt_s = drive.dt_s.segment(first, n);
  part.lat_deg = drive.lat_deg.segment(first, n);
  part.lon_deg = drive.lon_deg.segment(first, n);
  part.gnss_step_m = gnss_step_distances_m(part.lat_deg, part.lon_deg);
  part.can_speed_mps = drive.can_speed_mps.segment(first, n);
  part.gyro_down_radps = drive.gyro_down_radps.segment(first, n);
  part.steering_deg = drive.steering_deg.segment(first, n);
  part.gap.assign(drive.gap.begin() + first, drive.gap.begin() + last + 1);
  part.dt_s[n - 1] = NAN;
  part.gap.back() = 0;
  return part;
}

/// The segments of one simulated clean drive of `segments` minutes as detect holds them: each a
/// route's one-minute segment with its test fixes, one fix lost between segments, and the boot
/// clock jittered by `boot_jitter_s` (the GNSS clock, t_utc_s and dt_s, is not). `gap_after`: a
/// segment after which the car stands switched off for 60 s (those fixes are not logged).
CleanDrives simulated_route(int segments, double boot_jitter_s, int gap_after = -1, std::uint64_t seed = 3) {
  testing::SimulatedDriveOptions options;
  options.duration_s = kSegmentS * segments;
  options.seed = seed;
  const DetectorInput drive = testing::simulated_drive(options);
  std::mt19937_64 engine(seed + 100);
  std::normal_distribution<double> normal(0.0, 1.0);
  CleanDrives drives;
  const auto per_segment = static_cast<Eigen::Index>(std::lround(kSegmentS / 0.1));
  for (int k = 0; k < segments; ++k) {
    const Eigen::Index first = k * per_segment + (k > 0 ? 1 : 0);  // align drops a fix at the boundary
    DetectorInput part = stretch(drive, first, (k + 1) * per_segment - 1);
    AlignedSegment segment;
    segment.source = fmt::format("Chunk_1/0000000000000003|2019-06-03--16-12-25/{}", k);
    const double switched_off_s = gap_after >= 0 && k > gap_after ? 60.0 : 0.0;
    segment.t_utc_s = part.t_boot_s.array() + 1.5e9 + switched_off_s;
    for (Eigen::Index i = 0; i < part.fix_count(); ++i)
      part.t_boot_s[i] += switched_off_s + boot_jitter_s * normal(engine);
    segment.t_boot_s = part.t_boot_s;
    segment.lat_deg = part.lat_deg;
    segment.lon_deg = part.lon_deg;
    drives.ranges.push_back({{}, {}, {1, part.fix_count() + 1}});  // every residual a clean test one
    drives.segments.push_back(std::move(segment));
    drives.inputs.push_back(std::move(part));
  }
  for (std::size_t split = 0; split < 3; ++split)
    drives.monitor_runs.push_back(route_runs(drives.segments, drives.ranges, split));
  return drives;
}

/// The monitor with the simulated drive's noise, designed for 1 false alarm per hour at 10 Hz.
DetectorSpec monitor_spec(const DetectOptions& options) {
  DetectorSpec spec = detector_specs(options, 0.0).front();
  const testing::SimulatedDriveOptions drive;
  MonitorOptions& monitor = spec.monitor;
  monitor.noise.position_white_m = drive.position_white_m;
  monitor.noise.position_walk_m2ps = drive.position_walk_m2ps;
  monitor.noise.speed_scale_error = 0.02;
  monitor.noise.gyro_bias_error_radps = 3e-3;
  monitor.noise.gyro_noise_rad_per_sqrt_s = 1e-4;
  monitor.noise.gyro_scale_error = 0.0;
  monitor.thresholds = monitor_thresholds_for_rate(monitor, 1.0, 10.0);
  spec.threshold = 1.0;
  return spec;
}

DetectOptions route_options() {
  DetectOptions options;
  options.detectors = {"monitor"};
  options.thresholds.false_alarms_per_hour = 1.0;
  options.monitor.monitor_continuity = MonitorContinuity::route;
  return options;
}

Eigen::Index scored_fixes(const DetectorOutput& output) {
  return (output.score.array() == output.score.array()).count();  // NaN: not scored
}

int alarm_events(const std::vector<std::uint8_t>& alarm) {
  int events = 0;
  for (std::size_t i = 0; i < alarm.size(); ++i) events += alarm[i] && (i == 0 || !alarm[i - 1]) ? 1 : 0;
  return events;
}

TEST(ConcatenateDrive, CarriesEveryColumnAndTimesEachBoundaryStepByTheGivenClock) {
  const CleanDrives drives = simulated_route(2, 0.0);
  std::vector<DetectorInput> parts = drives.inputs;
  for (DetectorInput& part : parts) {  // the optional columns too
    part.predicted_step_m = part.gnss_step_m;
    part.wheel_speed_rear_left_mps = part.can_speed_mps.array() - 0.1;
    part.wheel_speed_rear_right_mps = part.can_speed_mps.array() + 0.1;
  }
  const DetectorInput all = concatenate_drive(parts, {0.2});
  const Eigen::Index n0 = parts[0].fix_count(), n = n0 + parts[1].fix_count();
  ASSERT_EQ(all.fix_count(), n);
  all.validate("concatenated");
  EXPECT_TRUE(all.has_gyro());
  EXPECT_TRUE(all.has_rear_wheel_speeds());
  EXPECT_EQ(all.gyro_down_radps[n0], parts[1].gyro_down_radps[0]);
  EXPECT_EQ(all.wheel_speed_rear_right_mps[n - 1], parts[1].wheel_speed_rear_right_mps[n - n0 - 1]);
  EXPECT_EQ(all.steering_deg[n0 + 3], parts[1].steering_deg[3]);
  EXPECT_EQ(all.dt_s[n0 - 1], 0.2);  // two epochs: a dropped one at the boundary
  EXPECT_EQ(all.gap[static_cast<std::size_t>(n0 - 1)], 1);
  EXPECT_NEAR(all.gnss_step_m[n0 - 1], 2.0 * parts[0].gnss_step_m[n0 - 2], 1.0);  // about two steps
  EXPECT_TRUE(std::isnan(all.predicted_step_m[n0 - 1]));  // no prediction spans two segments
  EXPECT_TRUE(std::isnan(all.dt_s[n - 1]));
  EXPECT_NEAR(concatenate_drive(parts).dt_s[n0 - 1], 0.2, 1e-9);  // the boot clock's, unjittered here
}

TEST(ConcatenateDrive, RefusesDrivesOutOfOrderOrWithOtherSensors) {
  const CleanDrives drives = simulated_route(2, 0.0);
  EXPECT_THROW(concatenate_drive({drives.inputs[1], drives.inputs[0]}), DataError);
  DetectorInput no_gyro = drives.inputs[1];
  no_gyro.gyro_down_radps = Eigen::VectorXd();
  EXPECT_THROW(concatenate_drive({drives.inputs[0], no_gyro}), DataError);
  EXPECT_THROW(concatenate_drive(drives.inputs, {-0.1}), DataError);
}

TEST(RouteContinuity, CutBackScoresLineUpWithTheSegmentsAndOnlyTheFirstLearns) {
  const CleanDrives drives = simulated_route(4, 0.01);
  const DetectOptions options = route_options();
  const DetectorSpec spec = monitor_spec(options);
  ASSERT_TRUE(runs_through_routes(spec, options));
  ASSERT_EQ(drives.monitor_runs[kSplitTest].runs.size(), 1u);
  const std::vector<DetectorOutput> route = run_through_route(spec, drives, {0, 1, 2, 3}, options);
  ASSERT_EQ(route.size(), 4u);
  Eigen::Index route_scored = 0, segment_scored = 0, later_learning_fixes = 0;
  for (std::size_t s = 0; s < 4; ++s) {
    const DetectorOutput alone = run_on_segment(spec, drives, s, drives.inputs[s], options);
    ASSERT_EQ(route[s].score.size(), drives.inputs[s].fix_count());
    ASSERT_EQ(route[s].alarm.size(), static_cast<std::size_t>(drives.inputs[s].fix_count()));
    route_scored += scored_fixes(route[s]);
    segment_scored += scored_fixes(alone);
    if (s == 0) {
      // The first segment is the run's start: the same fixes scored, the same scores.
      EXPECT_EQ(scored_fixes(route[s]), scored_fixes(alone));
      for (Eigen::Index i = 0; i < alone.score.size(); ++i) {
        if (!std::isnan(alone.score[i])) {
          EXPECT_NEAR(route[s].score[i], alone.score[i], 1e-9) << i;
        }
      }
    } else {
      // A later one is scored from its first fix: the monitor learnt on the segments before it.
      EXPECT_EQ(scored_fixes(route[s]), drives.inputs[s].fix_count());
      EXPECT_LT(scored_fixes(alone), drives.inputs[s].fix_count());
      later_learning_fixes += drives.inputs[s].fix_count() - scored_fixes(alone);
    }
  }
  // Per segment, every segment loses its learning stretch; through the route, only the first does.
  EXPECT_EQ(route_scored - segment_scored, later_learning_fixes);
}

TEST(RouteContinuity, FourCleanMinutesThroughOneMonitorRaiseNoAlarmAtTheBoundaries) {
  // 1 per hour designed: 0.07 events expected in 4 minutes, at or above 1 with probability 0.065.
  const CleanDrives drives = simulated_route(4, 0.01);
  const DetectOptions options = route_options();
  const DetectorSpec spec = monitor_spec(options);
  int events = 0;
  for (const DetectorOutput& output : run_through_route(spec, drives, {0, 1, 2, 3}, options))
    events += alarm_events(output.alarm);
  EXPECT_EQ(events, 0);
}

TEST(RouteContinuity, TimingEachBoundaryByTheBootClockWouldAlarmAtTheBoundaries) {
  // Why the boundary steps take the GNSS clock: the fixes' 10 ms logging jitter on the boot clock
  // is 0.12 m along the track at 12 m/s, several sigmas of the monitor's along-track innovation.
  const CleanDrives drives = simulated_route(4, 0.01);
  const DetectOptions options = route_options();
  const DetectorSpec spec = monitor_spec(options);
  const DetectorOutput boot_clock =
      run_detector(spec, concatenate_drive(drives.inputs), options, drives.motion, 0.0);
  EXPECT_GE(alarm_events(boot_clock.alarm), 1);
}

TEST(RouteContinuity, AGapOrASegmentOutOfOrderRestartsTheMonitor) {
  const CleanDrives drives = simulated_route(4, 0.0, 1);  // switched off for a minute after segment 1
  const RouteRuns& runs = drives.monitor_runs[kSplitTest];
  ASSERT_EQ(runs.runs.size(), 2u);
  EXPECT_EQ(runs.runs[0], (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(runs.runs[1], (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(runs.restarts, 1u);
  EXPECT_EQ(runs.run_of(3), 1);
  const DetectOptions options = route_options();
  const DetectorSpec spec = monitor_spec(options);
  // After the restart the monitor learns again: segment 2 scores as it would alone.
  const std::vector<DetectorOutput> after = run_through_route(spec, drives, runs.runs[1], options);
  EXPECT_EQ(scored_fixes(after[0]), scored_fixes(run_on_segment(spec, drives, 2, drives.inputs[2], options)));

  CleanDrives swapped = simulated_route(3, 0.0);
  std::swap(swapped.segments[1], swapped.segments[2]);
  const RouteRuns out_of_order = route_runs(swapped.segments, swapped.ranges, kSplitTest);
  EXPECT_EQ(out_of_order.runs.size(), 3u);  // 0 -> 2 skips a minute, 2 -> 1 goes back in time
  EXPECT_EQ(out_of_order.restarts, 2u);
}

TEST(RouteContinuity, AnAttackedSegmentMeetsTheMonitorWarmedOnTheSegmentsBeforeIt) {
  const CleanDrives drives = simulated_route(3, 0.0);
  const DetectOptions route = route_options();
  DetectOptions segment = route;
  segment.monitor.monitor_continuity = MonitorContinuity::segment;
  const DetectorSpec spec = monitor_spec(route);
  DetectorInput spoofed = drives.inputs[2];
  for (Eigen::Index i = 200; i < spoofed.fix_count(); ++i)  // 1 m/s north from 20 s into the segment
    spoofed.lat_deg[i] += 0.1 * static_cast<double>(i - 200) / 111320.0;
  spoofed.gnss_step_m = gnss_step_distances_m(spoofed.lat_deg, spoofed.lon_deg);
  const DetectorOutput warmed = run_on_attacked_segment(spec, drives, 2, spoofed, route);
  const DetectorOutput cold = run_on_attacked_segment(spec, drives, 2, spoofed, segment);
  ASSERT_EQ(warmed.score.size(), spoofed.fix_count());
  EXPECT_FALSE(std::isnan(warmed.score[0]));  // scored from the first fix
  EXPECT_TRUE(std::isnan(cold.score[0]));
  EXPECT_EQ(alarm_events({warmed.alarm.begin(), warmed.alarm.begin() + 200}), 0);
  EXPECT_GE(alarm_events({warmed.alarm.begin() + 200, warmed.alarm.end()}), 1);
}

}  // namespace
}  // namespace gnssguard
