// Thresholds for a false-alarm budget on clean drives: alarm events (a run of alarms counts once)
// per clean hour, and the lowest threshold that keeps them within a budget.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gnssguard {

/// Alarm events in [begin, end): a run of consecutive alarms counts once.
std::size_t alarm_event_count(const std::vector<std::uint8_t>& alarm, std::size_t begin, std::size_t end);

/// A clean drive's scores and its length.
struct CleanScores {
  Eigen::VectorXd score;
  double duration_s = 0.0;
};

/// A threshold chosen for a false-alarm budget on clean drives, and what it achieves there.
struct FalseAlarmOperatingPoint {
  double threshold = NAN;              ///< alarm = score > threshold
  double false_alarms_per_hour = NAN;  ///< achieved on the clean drives (<= the target)
  std::size_t alarm_events = 0;
  double clean_hours = 0.0;
};

/// The lowest threshold t at which no threshold >= t gives more than `target_per_hour` alarm events
/// per clean hour (events are counted as alarm_event_count does: a run of alarms is one event, NaN
/// never alarms). Raising a threshold can split one run into two, so the event count is not
/// monotone in t; requiring the budget for every higher threshold too makes the point one that a
/// small increase of t cannot break. Target 0 gives the largest finite clean score. Candidates are
/// the clean scores themselves (where the count changes) and one below the smallest. The achieved
/// rate moves in steps of 1 / clean hours, so the target is met from below, not exactly.
/// Throws DataError on a negative or NaN target, or no clean driving time.
FalseAlarmOperatingPoint threshold_for_false_alarm_rate(const std::vector<CleanScores>& clean,
                                                        double target_per_hour);

}  // namespace gnssguard
