// Designed thresholds of the consistency monitor.
#include "detection/thresholds/monitor_thresholds.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "stats/cusum_run_length.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {

MonitorThresholds monitor_thresholds_for_rate(const MonitorOptions& options, double false_alarms_per_hour,
                                              double fix_rate_hz) {
  if (!(false_alarms_per_hour > 0)) {
    throw ConfigError("", "detect.false_alarms_per_hour",
                      fmt::format("expected a rate > 0, got {}", false_alarms_per_hour));
  }
  if (!(fix_rate_hz > 0))
    throw ConfigError("", "fix_rate_hz", fmt::format("expected > 0, got {}", fix_rate_hz));
  const double fixes_per_hour = fix_rate_hz * 3600.0;
  const double nis_tail = 0.5 * false_alarms_per_hour / fixes_per_hour;
  if (!(nis_tail < 1.0)) {
    throw ConfigError("", "detect.false_alarms_per_hour",
                      fmt::format("{} per hour is more than one alarm per fix at {} Hz",
                                  false_alarms_per_hour, fix_rate_hz));
  }
  MonitorThresholds thresholds;
  thresholds.designed_per_hour = false_alarms_per_hour;
  thresholds.designed_fix_rate_hz = fix_rate_hz;
  // The window sums min(NIS, nis_clip): smaller than the NIS sum, so the chi-square quantile bounds
  // its tail (the rate is at most the design). The CUSUMs run on clipped components divided by their
  // standard deviation: mean 0, variance 1, as Siegmund's approximation assumes.
  thresholds.windowed_nis = chi_square_upper_quantile(nis_tail, 2.0 * options.nis_window_fixes);
  thresholds.cusum =
      cusum_threshold_for_run_length(options.cusum_drift_k, fixes_per_hour / (false_alarms_per_hour / 8.0));
  return thresholds;
}

}  // namespace gnssguard
