// Detection metrics and ROC curves.
#include "detection/evaluation/metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "detection/signals/detector_io.hpp"
#include "detection/thresholds/threshold_rule.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {

AttackDetection score_attack(const Eigen::VectorXd& t_boot_s, const Eigen::VectorXd& true_lat_deg,
                             const Eigen::VectorXd& true_lon_deg, const SpoofedTrack& spoofed,
                             const std::vector<std::uint8_t>& alarm) {
  const auto n = static_cast<std::size_t>(t_boot_s.size());
  if (alarm.size() != n || spoofed.attacked.size() != n ||
      static_cast<std::size_t>(true_lat_deg.size()) != n) {
    throw DataError("", "alarm",
                    fmt::format("expected {} fixes in alarms, attacked flags and true track, got {}, {}, {}",
                                n, alarm.size(), spoofed.attacked.size(), true_lat_deg.size()));
  }
  AttackDetection result;
  const auto onset = static_cast<std::size_t>(spoofed.onset_fix);
  result.false_alarms_before_onset = alarm_event_count(alarm, 0, onset);
  for (std::size_t i = onset; i < n; ++i) {
    if (!spoofed.attacked[i]) continue;
    const double offset_m =
        haversine_distance_m(true_lat_deg[i], true_lon_deg[i], spoofed.lat_deg[i], spoofed.lon_deg[i]);
    if (alarm[i]) {
      result.detected = true;
      result.first_detection_fix = static_cast<Eigen::Index>(i);
      result.time_to_detect_s = t_boot_s[i] - t_boot_s[spoofed.onset_fix];
      result.offset_at_detection_m = offset_m;
      break;
    }
    result.max_undetected_offset_m = std::max(result.max_undetected_offset_m, offset_m);
  }
  return result;
}

double false_alarms_per_hour(const std::vector<std::vector<std::uint8_t>>& clean_alarms,
                             const std::vector<double>& durations_s) {
  if (clean_alarms.size() != durations_s.size()) {
    throw DataError(
        "", "clean drives",
        fmt::format("expected one duration per drive ({}), got {}", clean_alarms.size(), durations_s.size()));
  }
  double events = 0.0, hours = 0.0;
  for (std::size_t d = 0; d < clean_alarms.size(); ++d) {
    events += static_cast<double>(alarm_event_count(clean_alarms[d], 0, clean_alarms[d].size()));
    hours += durations_s[d] / 3600.0;
  }
  if (!(hours > 0))
    throw DataError("", "clean drives", fmt::format("expected driving time > 0, got {} h", hours));
  return events / hours;
}

RocCurve roc_curve(const std::vector<CleanScores>& clean, const std::vector<AttackScores>& attacks,
                   const std::vector<double>& thresholds) {
  double clean_fixes = 0.0, clean_hours = 0.0;
  for (const CleanScores& drive : clean) {
    clean_fixes += static_cast<double>(drive.score.array().isFinite().count());
    clean_hours += drive.duration_s / 3600.0;
  }
  if (!(clean_fixes > 0) || !(clean_hours > 0) || attacks.empty()) {
    throw DataError("", "roc",
                    fmt::format("expected clean fixes, clean hours and attacks, got {}, {}, {}", clean_fixes,
                                clean_hours, attacks.size()));
  }
  // An attack is detected at threshold t when its largest attacked-fix score exceeds t.
  std::vector<double> attack_peak;
  for (const AttackScores& attack : attacks) {
    double peak = -INFINITY;
    for (Eigen::Index i = 0; i < attack.score.size(); ++i) {
      if (attack.attacked[i] && std::isfinite(attack.score[i])) peak = std::max(peak, attack.score[i]);
    }
    attack_peak.push_back(peak);
  }
  RocCurve curve;
  for (double threshold : thresholds) {
    RocPoint point{threshold, 0.0, 0.0, 0.0};
    double above = 0.0, events = 0.0;
    for (const CleanScores& drive : clean) {
      const std::vector<std::uint8_t> alarm = alarms_above(drive.score, threshold);
      above += static_cast<double>(std::count(alarm.begin(), alarm.end(), 1));
      events += static_cast<double>(alarm_event_count(alarm, 0, alarm.size()));
    }
    point.false_alarm_rate = above / clean_fixes;
    point.false_alarms_per_hour = events / clean_hours;
    point.detection_probability =
        static_cast<double>(
            std::count_if(attack_peak.begin(), attack_peak.end(), [&](double p) { return p > threshold; })) /
        static_cast<double>(attack_peak.size());
    curve.points.push_back(point);
  }
  std::vector<std::pair<double, double>> xy{{0.0, 0.0}, {1.0, 1.0}};
  for (const RocPoint& p : curve.points) xy.emplace_back(p.false_alarm_rate, p.detection_probability);
  std::sort(xy.begin(), xy.end());
  for (std::size_t k = 1; k < xy.size(); ++k) {
    curve.auc += 0.5 * (xy[k].first - xy[k - 1].first) * (xy[k].second + xy[k - 1].second);
  }
  return curve;
}

std::vector<double> roc_thresholds(const std::vector<CleanScores>& clean,
                                   const std::vector<AttackScores>& attacks, std::size_t count) {
  Eigen::Index total = 0;
  for (const auto& d : clean) total += d.score.size();
  for (const auto& a : attacks) total += a.score.size();
  Eigen::VectorXd pooled(total);
  Eigen::Index at = 0;
  auto append = [&](const Eigen::VectorXd& score) {
    pooled.segment(at, score.size()) = score;
    at += score.size();
  };
  for (const auto& d : clean) append(d.score);
  for (const auto& a : attacks) append(a.score);
  const double lowest = finite_percentile(pooled, 0.0);
  if (std::isnan(lowest)) throw DataError("", "roc", "expected finite scores to sweep, got none");
  std::vector<double> thresholds{std::nextafter(lowest, -INFINITY)};
  for (std::size_t k = 0; k < count; ++k) {
    thresholds.push_back(
        finite_percentile(pooled, 100.0 * static_cast<double>(k + 1) / static_cast<double>(count)));
  }
  std::sort(thresholds.begin(), thresholds.end());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
  return thresholds;
}

}  // namespace gnssguard
