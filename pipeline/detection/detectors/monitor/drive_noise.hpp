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
};

/// The grid (1e-6 or 1e-7 deg) on which the drive's first 100 latitudes and longitudes all lie.
DriveNoise measure_drive_noise(const DetectorInput& input);

/// The monitor's options for this drive: the quantisation variance added to the white GNSS noise.
MonitorOptions options_for_drive(MonitorOptions options, const DriveNoise& drive);

}  // namespace gnssguard
