// Alarm events and the threshold for a false-alarm budget.
#include "detection/thresholds/false_alarm_budget.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gnssguard {

std::size_t alarm_event_count(const std::vector<std::uint8_t>& alarm, std::size_t begin, std::size_t end) {
  std::size_t events = 0;
  end = std::min(end, alarm.size());
  for (std::size_t i = begin; i < end; ++i) {
    if (alarm[i] && (i == begin || !alarm[i - 1])) ++events;
  }
  return events;
}

FalseAlarmOperatingPoint threshold_for_false_alarm_rate(const std::vector<CleanScores>& clean,
                                                        double target_per_hour) {
  if (!(target_per_hour >= 0.0))
    throw DataError("", "false-alarm target",
                    fmt::format("expected a rate >= 0 per hour, got {}", target_per_hour));
  FalseAlarmOperatingPoint point;
  for (const CleanScores& drive : clean) point.clean_hours += drive.duration_s / 3600.0;
  if (!(point.clean_hours > 0.0))
    throw DataError("", "clean drives",
                    fmt::format("expected driving time > 0, got {} h", point.clean_hours));
  // Lowering the threshold past a score value alarms every fix with that value at once; each newly
  // alarmed fix adds one event, minus one per alarmed neighbour it joins (same drive).
  struct Fix {
    double score;
    std::size_t drive;
    Eigen::Index index;
  };
  std::vector<Fix> fixes;
  std::vector<std::vector<std::uint8_t>> alarmed(clean.size());
  for (std::size_t d = 0; d < clean.size(); ++d) {
    alarmed[d].assign(static_cast<std::size_t>(clean[d].score.size()), 0);
    for (Eigen::Index i = 0; i < clean[d].score.size(); ++i) {
      if (std::isfinite(clean[d].score[i])) fixes.push_back({clean[d].score[i], d, i});
    }
  }
  if (fixes.empty()) return point;  // nothing can alarm: any threshold meets the budget, none is meaningful
  std::sort(fixes.begin(), fixes.end(), [](const Fix& a, const Fix& b) { return a.score > b.score; });
  // Event budget in events, with a little slack so that target = k / hours admits k events.
  const double budget = target_per_hour * point.clean_hours * (1.0 + 1e-12);
  long events = 0;
  point.threshold = fixes.front().score;
  for (std::size_t at = 0; at < fixes.size();) {
    const double value = fixes[at].score;
    for (; at < fixes.size() && fixes[at].score == value; ++at) {
      std::vector<std::uint8_t>& drive = alarmed[fixes[at].drive];
      const auto i = static_cast<std::size_t>(fixes[at].index);
      drive[i] = 1;
      events += 1 - (i > 0 && drive[i - 1] ? 1 : 0) - (i + 1 < drive.size() && drive[i + 1] ? 1 : 0);
    }
    if (static_cast<double>(events) > budget) break;
    // Every fix scoring >= value now alarms: that is the threshold just below value, i.e. the next
    // lower score (or, after the lowest, a hair below it).
    point.threshold = at < fixes.size() ? fixes[at].score : std::nextafter(value, -INFINITY);
    point.alarm_events = static_cast<std::size_t>(events);
  }
  point.false_alarms_per_hour = static_cast<double>(point.alarm_events) / point.clean_hours;
  return point;
}

}  // namespace gnssguard
