// The consistency monitor over a whole drive (a DetectorInput), through the streaming API, so the
// batch scores detect records are exactly what a monitor in the car would have raised.
#pragma once

#include <vector>

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"

namespace gnssguard {

/// The monitor's options for a fused heading rate: its gyro bias starts at 0 (the fusion took the
/// gyro's bias out); its heading-rate noise comes per sample (fused_rate_sample_sigma_radps).
MonitorOptions options_for_fused_rate(MonitorOptions options);

/// The per-sample sigma that gives the monitor, which adds (sigma x spacing)^2 of heading variance per
/// sample, the heading variance a rate error of sigma_radps correlated over error_correlation_s builds
/// up (2 x correlation x sigma^2 per second). The sigma comes from CAN, steering, wheel speeds and
/// gyro only: a spoofer cannot raise it.
double fused_rate_sample_sigma_radps(double sigma_radps, double spacing_s, double error_correlation_s);

/// The monitor's score at every fix of `input`: speed and heading rate (motion.heading_source: the
/// gyro, or the steering model when there is none or it is "steering", no bias subtracted, the
/// filter estimates it; or the fused rate, each sample with its own sigma) are pushed at
/// each fix's time on the GNSS clock (cumulative dt_s), then the fix.
std::vector<MonitorScore> run_monitor(const DetectorInput& input, const MonitorOptions& options,
                                      const MotionOptions& motion);

/// As a detector: residual = each fix's NIS, score = MonitorScore::score (NaN where not
/// evaluated), alarm where score > threshold (1 for the designed thresholds).
DetectorOutput run_monitor_detector(const DetectorInput& input, const MonitorOptions& options,
                                    const MotionOptions& motion, double threshold = 1.0);

}  // namespace gnssguard
