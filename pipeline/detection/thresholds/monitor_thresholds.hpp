// The monitor's thresholds from a designed false-alarm rate: the windowed NIS is chi-square with
// 2 x window degrees of freedom on a clean drive, and each CUSUM runs on N(0, 1) whitened
// innovations, so both thresholds follow from the rate without any clean data.
#pragma once

#include "detection/detectors/monitor/consistency_monitor.hpp"

namespace gnssguard {

/// Thresholds for `false_alarms_per_hour` (> 0) at `fix_rate_hz` (> 0) fixes per second: half the
/// rate goes to the windowed NIS, as the per-evaluation tail probability (R / 2) / (fixes per hour)
/// of chi-square(2 x nis_window_fixes) (an upper bound on the alarm-event rate: overlapping windows
/// exceed together); the other half is split over the four one-sided CUSUMs, each set by Siegmund's
/// run length (fixes per hour) / (R / 8). Throws ConfigError for a rate or fix rate <= 0.
MonitorThresholds monitor_thresholds_for_rate(const MonitorOptions& options, double false_alarms_per_hour,
                                              double fix_rate_hz);

}  // namespace gnssguard
