// Per-drive noise from the drive's own data.
#include "detection/detectors/monitor/drive_noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "detection/thresholds/monitor_thresholds.hpp"

namespace gnssguard {
namespace {

constexpr double kMetresPerDegreeLatitude = 111320.0;
// The grid is the logger's format, fixed when logging starts: read off the drive's first fixes, so a
// spoofer taking over later can neither choose it nor, by leaving it, change it.
constexpr Eigen::Index kGridFixes = 100;
constexpr int kMinimumGridFixes = 20;
constexpr double kStandstillSpeedMps = 0.3;  // as NoiseModel's: below it a held fix is the car standing

bool on_grid(const Eigen::VectorXd& degrees, double step_deg) {
  int finite = 0;
  for (Eigen::Index i = 0; i < std::min(degrees.size(), kGridFixes); ++i) {
    if (!std::isfinite(degrees[i])) continue;
    const double units = degrees[i] / step_deg;
    if (std::abs(units - std::round(units)) > 1e-3) return false;
    ++finite;
  }
  return finite >= kMinimumGridFixes;
}

}  // namespace

DriveNoise measure_drive_noise(const DetectorInput& input) {
  DriveNoise drive;
  // Coarser grids than 1e-6 deg (0.11 m) are not honoured: a fake written on a 1e-5 grid would buy
  // itself 0.3 m of noise. Real loggers write 6 or 7 decimals.
  for (double step : {1e-6, 1e-7}) {
    if (on_grid(input.lat_deg, step) && on_grid(input.lon_deg, step)) {
      drive.quantisation_step_deg = step;
      // Latitude's metres per degree, the larger of the two axes, so the sigma overbounds both.
      drive.quantisation_sigma_m = step * kMetresPerDegreeLatitude / std::sqrt(12.0);
      break;
    }
  }
  // The update pattern, like the grid, is the receiver's and logger's, set when logging starts.
  std::vector<double> steps;
  int held_run = 0;
  const Eigen::Index n = std::min(input.fix_count(), kGridFixes + 1);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    if (input.dt_s.size() > i && std::isfinite(input.dt_s[i]) && input.dt_s[i] > 0)
      steps.push_back(input.dt_s[i]);
    const bool moving =
        input.can_speed_mps.size() > i + 1 && input.can_speed_mps[i + 1] >= kStandstillSpeedMps;
    const bool held =
        moving && input.lat_deg[i + 1] == input.lat_deg[i] && input.lon_deg[i + 1] == input.lon_deg[i];
    held_run = held ? held_run + 1 : 0;
    drive.held_fix_run = std::max(drive.held_fix_run, held_run);
  }
  if (static_cast<int>(steps.size()) >= kMinimumGridFixes) {
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                     sorted.end());
    drive.fix_interval_s = sorted[sorted.size() / 2];
    double seconds = 0.0;
    int dropped = 0;
    for (double step : steps) seconds += step, dropped += step > 1.5 * drive.fix_interval_s ? 1 : 0;
    drive.fix_rate_hz = static_cast<double>(steps.size()) / seconds;
    drive.dropped_epoch_fraction = static_cast<double>(dropped) / static_cast<double>(steps.size());
  }
  return drive;
}

MonitorOptions options_for_drive(MonitorOptions options, const DriveNoise& drive) {
  options.noise.position_white_m = std::hypot(options.noise.position_white_m, drive.quantisation_sigma_m);
  const MonitorThresholds& designed = options.thresholds;
  if (designed.designed_per_hour > 0.0 && designed.designed_fix_rate_hz > 0.0 && drive.fix_rate_hz > 0.0 &&
      std::abs(drive.fix_rate_hz / designed.designed_fix_rate_hz - 1.0) > 0.1) {
    const double window_s = options.nis_window_fixes / designed.designed_fix_rate_hz;
    options.nis_window_fixes = std::max(2, static_cast<int>(std::lround(window_s / drive.fix_interval_s)));
    options.thresholds = monitor_thresholds_for_rate(options, designed.designed_per_hour, drive.fix_rate_hz);
  }
  return options;
}

}  // namespace gnssguard
