// gnssguard's public API: one drive scored by any detector of the registry (the rows detect runs),
// with its threshold designed for a false-alarm rate from the detector's null model on that drive
// alone, as detect does with noise_learning = "drive" and false_alarms_per_hour set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gnssguard/drive.hpp"
#include "gnssguard/monitor.hpp"

namespace gnssguard::api {

/// The registry's detector names, in the order detect.h5 lists them.
std::vector<std::string> detector_names();

struct DetectorScoringOptions {
  /// The designed rate, alarm events per hour (> 0), at the drive's own fix rate (fixes / GNSS seconds).
  double false_alarms_per_hour = 1.0;
  /// The model's predicted step from fix i to fix i+1, m, one per fix (the LSTM's, or any other
  /// predictor's): the step detectors (paper, calibrated, cusum) score the GNSS step against it;
  /// the others do not read it.
  std::vector<double> predicted_step_m;
  /// Scores against this threshold instead of the designed one when set (finite). The cusum
  /// detector needs it: its null has no closed form, and detect fits its tail to clean validation
  /// drives, which one drive does not have.
  double threshold = std::numeric_limits<double>::quiet_NaN();
  /// The cusum detector's drift k, in sigmas of the step residual (detect takes a percentile of
  /// the clean validation residuals); needed with cusum, not read otherwise.
  double cusum_drift = std::numeric_limits<double>::quiet_NaN();
  MonitorOptions monitor;  ///< the monitor's settings; its two thresholds are designed for the rate
};

/// One detector on one drive.
struct DetectorScores {
  std::string detector;
  std::vector<double> score;         ///< the statistic per fix; NaN where not scored
  std::vector<std::uint8_t> alarm;   ///< score > threshold
  double threshold = 0.0;            ///< in the score's units
  std::string threshold_rule;        ///< how the threshold was set
  std::string units;                 ///< of the score
  std::size_t first_scored_fix = 0;  ///< fixes before it are the drive's learning stretch
};

/// Scores `drive` with the detector named `detector` (one of detector_names()). Detectors that
/// learn per drive learn on its first moving stretch and score the rest; the paper's detector
/// keeps its published threshold (gnss_error_m 1.5 + the paper's prediction error 0.065 m).
/// Throws (std::runtime_error, one line naming the drive's source or the setting) for an unknown
/// detector, a rate that is not > 0, a step detector without predicted_step_m, cusum without a
/// threshold and a drift, or series of different lengths.
DetectorScores score_drive_with(const Drive& drive, const std::string& detector,
                                const DetectorScoringOptions& options = {});

}  // namespace gnssguard::api
