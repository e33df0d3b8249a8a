// Each route scored against the tail of its car's earlier routes.
#include "detection/thresholds/car_tail.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/error.hpp"
#include "detection/thresholds/false_alarm_budget.hpp"
#include "stats/distributions.hpp"

namespace gnssguard {

std::string route_of(const std::string& source) {
  const std::size_t slash = source.find_last_of('/');
  return slash == std::string::npos ? source : source.substr(0, slash);
}

std::string car_of(const std::string& source) {
  const std::string route = route_of(source);
  const std::size_t slash = route.find_last_of('/');
  const std::string name = slash == std::string::npos ? route : route.substr(slash + 1);
  const std::size_t bar = name.find('|');
  return bar == std::string::npos ? route : route.substr(0, route.size() - name.size() + bar);
}

namespace {
constexpr double kShortHistoryHours = 2.0;
}  // namespace

std::size_t events_bounded_by(double rate_per_hour, double hours) {
  std::size_t events = 0;
  while (poisson_rate_upper_bound(events + 1, hours) <= rate_per_hour) ++events;
  return events;
}

std::vector<CarTailScale> car_tail_scales(const std::vector<ScoredSegment>& segments, double threshold,
                                          const DesignInputs& design, const std::string& detector) {
  std::vector<CarTailScale> scales(segments.size());
  std::vector<std::string> cars, routes;
  for (const ScoredSegment& segment : segments)
    cars.push_back(car_of(segment.source)), routes.push_back(route_of(segment.source));
  std::map<std::pair<std::size_t, int>, CarTailScale> learnt;  // by (where its history ends, kind)
  std::size_t route_begin = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    // Learnt on the car's driving before this route, one factor per route and kind; while that is
    // under kShortHistoryHours, on every earlier segment, so a new car's first routes learn too.
    if (s > 0 && routes[s] != routes[s - 1]) route_begin = s;
    const auto same_kind = [&](std::size_t e) {
      return cars[e] == cars[s] && segments[e].kind == segments[s].kind;
    };
    double hours_before_route = 0.0;
    for (std::size_t e = 0; e < route_begin; ++e)
      hours_before_route += same_kind(e) ? segments[e].hours : 0.0;
    const std::size_t history_end = hours_before_route < kShortHistoryHours ? s : route_begin;
    const auto key = std::make_pair(history_end, segments[s].kind);
    if (const auto found = learnt.find(key); found != learnt.end()) {
      scales[s] = found->second;
      continue;
    }
    DesignInputs history = design;
    history.validation_scores.clear();
    history.validation_hours = 0.0;
    std::vector<double> history_seconds;
    for (std::size_t e = 0; e < history_end; ++e) {
      if (!same_kind(e)) continue;
      history.validation_scores.push_back(segments[e].score);
      history.validation_hours += segments[e].hours;
      history_seconds.push_back(segments[e].hours * 3600.0);
    }
    scales[s].history_hours = history.validation_hours;
    if (history.validation_hours > 0.0) {
      // The history's own alarm events bound the threshold from below: with little history that is
      // its largest score, and a GPD of run maxima counts one event per run above the base level,
      // while a smooth statistic (a CUSUM, a windowed NIS) can rise above a high threshold more
      // than once within one such run.
      std::vector<CleanScores> clean;
      for (std::size_t e = 0; e < history.validation_scores.size(); ++e)
        clean.push_back({history.validation_scores[e], history_seconds[e]});
      const double bounded_rate =
          static_cast<double>(events_bounded_by(design.false_alarms_per_hour, history.validation_hours)) /
          history.validation_hours;
      double learnt_threshold = threshold_for_false_alarm_rate(clean, bounded_rate).threshold;
      try {
        learnt_threshold =
            std::max(learnt_threshold,
                     fit_score_tail(history, detector).threshold_for_rate(design.false_alarms_per_hour));
        scales[s].fitted = true;
      } catch (const DataError&) {
        // Fewer than kMinTailClusters runs above the base level: too little history for a tail yet.
      }
      if (std::isfinite(learnt_threshold)) scales[s].scale = std::max(1.0, learnt_threshold / threshold);
    }
    learnt[key] = scales[s];
  }
  return scales;
}

}  // namespace gnssguard
