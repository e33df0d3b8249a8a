// The consistency monitor over a whole drive (a DetectorInput), through the streaming API, so the
// batch scores detect records are exactly what a monitor in the car would have raised.
#pragma once

#include <vector>

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"

namespace gnssguard {

/// The median sigma of the fused heading rate over the drive's moving fixes (CAN speed at or above
/// standstill_speed_mps; every fix's largest sigma if it never moves).
double typical_fused_sigma_radps(const FusedHeadingRate& fused, const DetectorInput& input,
                                 double standstill_speed_mps);

/// The monitor's heading-rate noise for a fused rate of this sigma: the fused rate's error is a
/// correlated wander of about its sigma, so it joins the wobble candidates and the lowest one tried
/// is at most it (the bank chooses among them as it does for a gyro), and the gyro bias starts at
/// 0. The sigma comes from CAN, steering, wheel speeds and gyro only: a spoofer cannot raise it.
MonitorOptions options_for_fused_rate(MonitorOptions options, double fused_sigma_radps);

/// The monitor's score at every fix of `input`: speed and heading rate (motion.heading_source: the
/// gyro, or the steering model when there is none or it is "steering", no bias subtracted, the
/// filter estimates it; or the fused rate, with the noise of options_for_fused_rate) are pushed at
/// each fix's time on the GNSS clock (cumulative dt_s), then the fix.
std::vector<MonitorScore> run_monitor(const DetectorInput& input, const MonitorOptions& options,
                                      const MotionOptions& motion);

/// As a detector: residual = each fix's NIS, score = MonitorScore::score (NaN where not
/// evaluated), alarm where score > threshold (1 for the designed thresholds).
DetectorOutput run_monitor_detector(const DetectorInput& input, const MonitorOptions& options,
                                    const MotionOptions& motion, double threshold = 1.0);

}  // namespace gnssguard
