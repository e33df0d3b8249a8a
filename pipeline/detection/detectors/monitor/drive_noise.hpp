// Per-drive noise of the monitor, read off the drive's own data rather than the innovations: a
// spoofer controls the fixes and could inflate any noise estimated from how well they fit the dead
// reckoning, but not the grid its victim's logger writes them on, which is read off the drive's first
// fixes and bounded here. Why and what: docs/noise-models.md, "Per-drive noise".
#pragma once

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/signals/detector_io.hpp"

namespace gnssguard {

struct DriveNoise {
  double quantisation_step_deg = 0.0;  ///< grid the fixes are written on (0: none, or finer than 1e-7 deg)
  double quantisation_sigma_m =
      0.0;  ///< per-axis sigma the grid adds to every fix: step (m of latitude) / sqrt(12)
  // The receiver's update pattern over the first 100 fix steps (0 when they give none):
  double fix_interval_s = 0.0;          ///< median step: 0.1 s for 10 Hz, 0.2 s for 5 Hz
  double fix_rate_hz = 0.0;             ///< fixes per second of those steps, dropped epochs included
  double dropped_epoch_fraction = 0.0;  ///< steps longer than 1.5 x the median
  /// Longest run of fixes repeating the previous one while CAN says moving. Read, not applied: skipping
  /// held epochs (MonitorOptions::held_fixes_skipped) delayed a freeze's first alarm by their count.
  int held_fix_run = 0;
};

/// The grid (1e-6 or 1e-7 deg) on which the drive's first 100 latitudes and longitudes all lie, and
/// the update pattern of its first 100 steps.
DriveNoise measure_drive_noise(const DetectorInput& input);

/// The monitor's options for this drive: the quantisation variance added to the white GNSS noise;
/// and, for designed thresholds
/// (MonitorThresholds::designed_per_hour > 0) on a drive whose fix rate differs from the design's
/// by more than 10 %, the window scaled to the same seconds and both thresholds re-derived at the
/// drive's rate, so the designed rate is per hour whatever the receiver's rate.
MonitorOptions options_for_drive(MonitorOptions options, const DriveNoise& drive);

}  // namespace gnssguard
