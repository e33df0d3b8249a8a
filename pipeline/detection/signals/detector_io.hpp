// What every spoofing detector reads (one value per GNSS fix) and what it returns: the residual,
// the statistic compared with the threshold, and the alarms.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "schema/aligned_segment.hpp"

namespace gnssguard {

/// Per fix i; "step i" is the move from fix i to fix i+1 (the last fix has no step: NaN).
struct DetectorInput {
  Eigen::VectorXd t_boot_s;
  Eigen::VectorXd dt_s;     ///< GNSS (utc_timestamp) time of step i, s
  Eigen::VectorXd lat_deg;  ///< the (possibly spoofed) fixes
  Eigen::VectorXd lon_deg;
  Eigen::VectorXd gnss_step_m;  ///< Haversine distance of step i from the fixes
  Eigen::VectorXd
      predicted_step_m;  ///< the model's step distance i -> i+1 (may be empty: motion detectors only)
  Eigen::VectorXd can_speed_mps;
  Eigen::VectorXd gyro_down_radps;             ///< may be empty (no gyro): the steering model is used instead
  Eigen::VectorXd steering_deg;                ///< CAN steering wheel angle, + = left (comma2k19 convention)
  std::vector<std::uint8_t> gap;               ///< 1 where step i is a dropped epoch (longer than nominal)
  Eigen::VectorXd wheel_speed_rear_left_mps;   ///< may be empty (no wheel speeds logged)
  Eigen::VectorXd wheel_speed_rear_right_mps;  ///< may be empty; both or neither

  Eigen::Index fix_count() const { return lat_deg.size(); }
  bool has_gyro() const { return gyro_down_radps.size() == lat_deg.size() && lat_deg.size() > 0; }
  bool has_rear_wheel_speeds() const {
    return lat_deg.size() > 0 && wheel_speed_rear_left_mps.size() == lat_deg.size() &&
           wheel_speed_rear_right_mps.size() == lat_deg.size();
  }
  /// Throws DataError naming `source` and the first column whose length differs from lat_deg.
  void validate(const std::string& source) const;
};

/// Haversine distance from fix i to fix i+1, m; NaN for the last fix.
Eigen::VectorXd gnss_step_distances_m(const Eigen::VectorXd& lat_deg, const Eigen::VectorXd& lon_deg);

/// The detector input for `lat_deg`/`lon_deg` (clean or spoofed fixes) with the vehicle's own
/// sensors from `sensors` and the model's `predicted_step_m` (may be empty).
DetectorInput make_detector_input(const AlignedSegment& sensors, const Eigen::VectorXd& lat_deg,
                                  const Eigen::VectorXd& lon_deg, const Eigen::VectorXd& predicted_step_m);

struct DetectorOutput {
  Eigen::VectorXd residual;         ///< the detector's raw residual (m or deg); NaN where not evaluated
  Eigen::VectorXd score;            ///< the statistic compared with the threshold; NaN never alarms
  std::vector<std::uint8_t> alarm;  ///< score > threshold
  double threshold = 0.0;
  /// Fixes before it were not scored (the drive's learning stretch, noise/drive_calibration.hpp):
  /// the time they span is no clean driving the detector was judged on.
  Eigen::Index first_scored_fix = 0;
};

/// 1 where score > threshold (NaN scores never alarm).
std::vector<std::uint8_t> alarms_above(const Eigen::VectorXd& score, double threshold);

}  // namespace gnssguard
