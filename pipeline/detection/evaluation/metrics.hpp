// Detection metrics: per attack (detected, time to detect, offsets), false alarms per hour on
// clean drives, and the ROC of a detector over a threshold sweep with its area (trapezoid rule).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "attack/scenario.hpp"
#include "detection/thresholds/false_alarm_budget.hpp"

namespace gnssguard {

struct AttackDetection {
  bool detected = false;  ///< any alarm at or after onset while attacked
  Eigen::Index first_detection_fix = -1;
  double time_to_detect_s = NAN;              ///< t of the first such alarm minus t of the onset fix
  double offset_at_detection_m = NAN;         ///< spoofed-to-true distance at that alarm
  double max_undetected_offset_m = 0.0;       ///< largest spoofed-to-true distance before it (or ever)
  std::size_t false_alarms_before_onset = 0;  ///< alarm events (runs) before the onset fix
};

/// Scores one detector's alarms on one spoofed track against the clean (true) positions.
AttackDetection score_attack(const Eigen::VectorXd& t_boot_s, const Eigen::VectorXd& true_lat_deg,
                             const Eigen::VectorXd& true_lon_deg, const SpoofedTrack& spoofed,
                             const std::vector<std::uint8_t>& alarm);

/// Alarm events per hour over clean drives: total events / total hours (durations_s[d] is the
/// length of drive d). Throws DataError on mismatched sizes or no driving time.
double false_alarms_per_hour(const std::vector<std::vector<std::uint8_t>>& clean_alarms,
                             const std::vector<double>& durations_s);

/// An attacked drive's scores and attacked flags.
struct AttackScores {
  Eigen::VectorXd score;
  std::vector<std::uint8_t> attacked;
};

struct RocPoint {
  double threshold = 0.0;
  double false_alarm_rate = 0.0;  ///< fraction of evaluated (finite-score) clean fixes above the threshold
  double false_alarms_per_hour = 0.0;  ///< alarm events per hour of clean driving
  double detection_probability = 0.0;  ///< fraction of attacks with an attacked fix above the threshold
};

struct RocCurve {
  std::vector<RocPoint> points;  ///< in the order of the thresholds given
  double auc = 0.0;  ///< area under detection probability vs false_alarm_rate, with (0,0) and (1,1) added
};

/// The ROC over `thresholds` (alarm = score > threshold). Throws DataError when there are no clean
/// fixes or no attacks to evaluate.
RocCurve roc_curve(const std::vector<CleanScores>& clean, const std::vector<AttackScores>& attacks,
                   const std::vector<double>& thresholds);

/// `count` thresholds at evenly spaced quantiles of all finite scores, plus one below the smallest
/// (everything alarms) and one at the largest (nothing alarms), ascending and unique.
std::vector<double> roc_thresholds(const std::vector<CleanScores>& clean,
                                   const std::vector<AttackScores>& attacks, std::size_t count);

}  // namespace gnssguard
