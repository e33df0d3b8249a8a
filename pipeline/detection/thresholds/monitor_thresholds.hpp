// The monitor's thresholds from a designed false-alarm rate: the window sums 2 x window whitened
// components each clipped at c (min(z^2, c^2), z ~ N(0, 1) on a clean drive: its tail by the
// saddlepoint approximation), and each CUSUM runs on clipped components scaled to unit variance
// (Siegmund), so both thresholds follow from the rate without any clean data.
#pragma once

#include "detection/detectors/monitor/consistency_monitor.hpp"

namespace gnssguard {

/// Thresholds for `false_alarms_per_hour` (> 0) at `fix_rate_hz` (> 0) fixes per second: half the
/// rate goes to the windowed NIS, as the per-evaluation tail probability (R / 2) / (fixes per hour)
/// of the sum of 2 x nis_window_fixes clipped chi-square(1) components (chi-square(2 x window) for
/// an infinite clip; an upper bound on the alarm-event rate: overlapping windows exceed together);
/// the other half is split over the four one-sided CUSUMs, each set for the run length
/// (fixes per hour) / (R / 8) by clipped_cusum_threshold_for_run_length. Records the design in the
/// thresholds. Throws ConfigError for a rate or fix rate <= 0.
MonitorThresholds monitor_thresholds_for_rate(const MonitorOptions& options, double false_alarms_per_hour,
                                              double fix_rate_hz);

/// P(sum of `count` independent min(z^2, c^2) > t), z ~ N(0, 1): Lugannani and Rice's saddlepoint
/// approximation (Butler, "Saddlepoint Approximations with Applications", 2007, 1.2.3); the
/// chi-square(count) tail for c = infinity. Clipped sums beyond count x c^2 are impossible (0).
double clipped_chi_square_sum_tail(int count, double clip_sigma, double t);

/// Average run length, in fixes, of the monitor's CUSUM max(0, S + clip(z, c) / sd - k) from 0 to
/// the first S > h on z ~ N(0, 1): the Markov-chain method of Brook and Evans (1972) on 100 cells.
/// Siegmund's formula holds for the Gaussian increment (c = infinity) but not for the clipped one,
/// whose lighter tail crosses less often (1.6 x the run length at k = 1, c = 2.5).
double clipped_cusum_average_run_length(double drift_k, double clip_sigma, double threshold_h);
/// The h >= 0 with that run length (> 1), by bisection. Throws NumericError for k <= 0.
double clipped_cusum_threshold_for_run_length(double drift_k, double clip_sigma, double run_length_samples);

/// The t whose clipped_chi_square_sum_tail is `tail` (0 < tail < 1), by bisection.
double clipped_chi_square_sum_quantile(int count, double clip_sigma, double tail);

}  // namespace gnssguard
