// The consistency monitor over a whole drive (a DetectorInput), through the streaming API, so the
// batch scores detect records are exactly what a monitor in the car would have raised.
#pragma once

#include <vector>

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"

namespace gnssguard {

/// The monitor's score at every fix of `input`: speed and heading rate (gyro, or the steering
/// model of `motion` when there is none or motion.use_gyro is false; no bias subtracted, the
/// filter estimates it) are pushed at each fix's time on the GNSS clock (cumulative dt_s), then the fix.
std::vector<MonitorScore> run_monitor(const DetectorInput& input, const MonitorOptions& options,
                                      const MotionOptions& motion);

/// As a detector: residual = each fix's NIS, score = MonitorScore::score (NaN where not
/// evaluated), alarm where score > threshold (1 for the designed thresholds).
DetectorOutput run_monitor_detector(const DetectorInput& input, const MonitorOptions& options,
                                    const MotionOptions& motion, double threshold = 1.0);

}  // namespace gnssguard
