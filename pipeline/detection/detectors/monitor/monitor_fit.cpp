// Overbounding the monitor's GNSS noise on clean training drives.
#include "detection/detectors/monitor/monitor_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "detection/detectors/monitor/monitor_detector.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {
namespace {

NoiseModel inflated(NoiseModel noise, double factor) {
  noise.position_white_m *= factor;
  noise.position_walk_m2ps *= factor * factor;
  noise.position_drift_mps *= factor;
  return noise;
}

struct Largest {
  double value = 0.0;
  std::size_t count = 0;
};

Largest largest_whitened(const std::vector<DetectorInput>& training, const MonitorOptions& options,
                         const MotionOptions& motion) {
  Largest largest;
  for (const DetectorInput& input : training) {
    for (const MonitorScore& s : run_monitor(input, options, motion)) {
      if (!s.evaluated) continue;
      largest.value = std::max(largest.value, s.whitened.cwiseAbs().maxCoeff());
      largest.count += 2;
    }
  }
  return largest;
}

}  // namespace

MonitorFit fit_monitor(const std::vector<DetectorInput>& training, const MotionOptions& motion,
                       MonitorOptions base) {
  base.noise = at_noise_floor(motion.noise);  // motion.noise need not come from a fit
  base.initial_speed_scale = motion.speed_scale;
  base.initial_gyro_bias_radps = motion.gyro_bias_radps;
  MonitorFit fit{base, 1.0, 0, 0.0};
  for (int iteration = 0; iteration < 8; ++iteration) {
    fit.options.noise = inflated(base.noise, fit.inflation);
    const Largest largest = largest_whitened(training, fit.options, motion);
    if (largest.count < 50) {
      throw DataError(
          "", "training split",
          fmt::format("expected at least 50 whitened innovations to fit the monitor, got {}", largest.count));
    }
    fit.innovations = largest.count;
    fit.largest_whitened = largest.value;
    // Two-sided: the largest |z| of n components reaches this about half the time.
    const double bound = normal_upper_quantile(0.25 / static_cast<double>(largest.count));
    const double ratio = largest.value / bound;
    if (ratio <= 1.0 + 1e-3 && (fit.inflation == 1.0 || ratio >= 0.98)) break;
    fit.inflation = std::max(1.0, fit.inflation * ratio);
  }
  fit.options.noise = inflated(base.noise, fit.inflation);
  return fit;
}

double fix_rate_hz(const std::vector<DetectorInput>& inputs) {
  double fixes = 0.0, seconds = 0.0;
  for (const DetectorInput& input : inputs) {
    for (Eigen::Index i = 0; i + 1 < input.fix_count(); ++i) {
      if (std::isfinite(input.dt_s[i])) seconds += input.dt_s[i], ++fixes;
    }
  }
  if (!(seconds > 0)) throw DataError("", "dt_s", "no time step to measure the fix rate on");
  return fixes / seconds;
}

}  // namespace gnssguard
