// Fitting the monitor on clean training drives: the noise model (noise/noise_fit.hpp) is a
// Gaussian fitted to variances, but real GNSS steps have heavier tails (single fixes 4-7 sigma
// off on comma's u-blox). As integrity monitors do (DeCleene, "Defining pseudorange integrity:
// overbounding", ION GPS 2000), the GNSS terms are inflated until the Gaussian bounds the
// training innovations: the largest whitened innovation of n is held to the normal quantile
// 1 - 0.5 / n, the value n Gaussian samples reach about half the time.
#pragma once

#include <vector>

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/signals/motion_residuals.hpp"

namespace gnssguard {

struct MonitorFit {
  MonitorOptions options;       ///< the base options with the inflated noise and the training scale and bias
  double inflation = 1.0;       ///< factor on the GNSS sigmas (white, walk^0.5, drift); >= 1
  std::size_t innovations = 0;  ///< whitened components it was judged on
  double largest_whitened = 0.0;  ///< their largest |value| after the inflation
};

/// Starts from `base` with noise = motion.noise, initial scale and bias = motion's, and inflates
/// the GNSS terms (a few fixed-point steps) until the largest training |whitened innovation|
/// reaches the normal quantile 1 - 0.5 / n. Throws DataError when the drives give fewer than 50
/// whitened components.
MonitorFit fit_monitor(const std::vector<DetectorInput>& training, const MotionOptions& motion,
                       MonitorOptions base = {});

/// The fix rate of `inputs`, fixes per second of GNSS time (for monitor_thresholds_for_rate).
double fix_rate_hz(const std::vector<DetectorInput>& inputs);

}  // namespace gnssguard
