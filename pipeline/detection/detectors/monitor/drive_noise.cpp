// Per-drive noise from the drive's own data.
#include "detection/detectors/monitor/drive_noise.hpp"

#include <algorithm>
#include <cmath>

namespace gnssguard {
namespace {

constexpr double kMetresPerDegreeLatitude = 111320.0;
// The grid is the logger's format, fixed when logging starts: read off the drive's first fixes, so a
// spoofer taking over later can neither choose it nor, by leaving it, change it.
constexpr Eigen::Index kGridFixes = 100;
constexpr int kMinimumGridFixes = 20;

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
  return drive;
}

MonitorOptions options_for_drive(MonitorOptions options, const DriveNoise& drive) {
  options.noise.position_white_m = std::hypot(options.noise.position_white_m, drive.quantisation_sigma_m);
  return options;
}

}  // namespace gnssguard
