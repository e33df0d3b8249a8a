// Each route scored against the tail of its car's earlier routes.
#include "detection/thresholds/car_tail.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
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

/// Whether any of `score` (NaN never alarms) is above `threshold`, as alarms_above decides an alarm.
bool any_above(const Eigen::VectorXd& score, double threshold) {
  for (Eigen::Index i = 0; i < score.size(); ++i) {
    if (score[i] > threshold) return true;
  }
  return false;
}
}  // namespace

std::size_t events_held_to(double rate_per_hour, double hours) {
  // A history of `hours` at exactly the designed rate holds rate x hours events on average. The
  // rule this replaces allowed only as many events as kept their upper 95 % Poisson bound at or
  // under the rate (12 in 20 h at 1 per hour): it held the history to about 0.6 of the designed
  // rate, and so set each factor above what the designed rate needs.
  const double expected = rate_per_hour * hours;
  return expected >= 1.0 ? static_cast<std::size_t>(std::floor(expected + 1e-9)) : 0;
}

void CarTailLimits::check() const {
  if (!(max_factor >= 1.0)) throw std::logic_error(fmt::format("car tail: max_factor {} < 1", max_factor));
  if (!(max_step_per_route >= 1.0))
    throw std::logic_error(fmt::format("car tail: max_step_per_route {} < 1", max_step_per_route));
}

std::vector<CarTailScale> car_tail_scales(const std::vector<ScoredSegment>& segments, double threshold,
                                          const DesignInputs& design, const std::string& detector,
                                          const CarTailLimits& limits) {
  limits.check();
  std::vector<CarTailScale> scales(segments.size());
  std::vector<std::string> cars, routes;
  for (const ScoredSegment& segment : segments)
    cars.push_back(car_of(segment.source)), routes.push_back(route_of(segment.source));
  std::map<std::pair<std::size_t, int>, CarTailScale> learnt;  // by (where its history ends, kind)
  // Per (car, kind): the factor in force at the end of its last route before this one, and the
  // route and factor it last had, for the step limit.
  std::map<std::pair<std::string, int>, double> factor_before_route;
  std::map<std::pair<std::string, int>, std::pair<std::string, double>> last_factor;
  std::size_t route_begin = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    // Learnt on the car's driving before this route, one factor per route and kind; while that is
    // under kShortHistoryHours, on every earlier segment, so a new car's first routes learn too.
    if (s > 0 && routes[s] != routes[s - 1]) route_begin = s;
    const int kind = segments[s].kind;
    const auto car_kind = std::make_pair(cars[s], kind);
    if (const auto last = last_factor.find(car_kind);
        last != last_factor.end() && last->second.first != routes[s])
      factor_before_route[car_kind] = last->second.second;
    const auto same_kind = [&](std::size_t e) { return cars[e] == cars[s] && segments[e].kind == kind; };
    // Vetting: a segment the detector alarmed on at the threshold it was scored with is no clean
    // driving a deployment could vouch for (it may be an attack), so no history holds it.
    const auto in_history = [&](std::size_t e) { return same_kind(e) && !(limits.vet && scales[e].alarmed); };
    double hours_before_route = 0.0;
    for (std::size_t e = 0; e < route_begin; ++e)
      hours_before_route += in_history(e) ? segments[e].hours : 0.0;
    const std::size_t history_end = hours_before_route < kShortHistoryHours ? s : route_begin;
    const auto key = std::make_pair(history_end, kind);
    if (const auto found = learnt.find(key); found != learnt.end()) {
      scales[s] = found->second;
    } else {
      DesignInputs history = design;
      history.validation_scores.clear();
      history.validation_hours = 0.0;
      std::vector<CleanScores> clean;
      for (std::size_t e = 0; e < history_end; ++e) {
        if (same_kind(e) && limits.vet && scales[e].alarmed) ++scales[s].vetted_out;
        if (!in_history(e)) continue;
        history.validation_scores.push_back(segments[e].score);
        history.validation_hours += segments[e].hours;
        clean.push_back({segments[e].score, segments[e].hours * 3600.0});
      }
      scales[s].history_hours = history.validation_hours;
      if (history.validation_hours > 0.0) {
        // The history's own alarm events bound the threshold from below: no more of them than the
        // designed rate gives on average in those hours; under 1 / rate hours that is none, so the
        // bound is the history's largest score, which claims less than the rate
        // (CarTailScale::from_maximum). A GPD of run maxima
        // counts one event per run above the base level, while a smooth statistic (a CUSUM, a
        // windowed NIS) can rise above a high threshold more than once within one such run.
        const std::size_t allowed = events_held_to(design.false_alarms_per_hour, history.validation_hours);
        const double empirical =
            threshold_for_false_alarm_rate(clean, static_cast<double>(allowed) / history.validation_hours)
                .threshold;
        double learnt_threshold = empirical;
        try {
          learnt_threshold =
              std::max(learnt_threshold,
                       fit_score_tail(history, detector).threshold_for_rate(design.false_alarms_per_hour));
          scales[s].fitted = true;
        } catch (const DataError&) {
          // Fewer than kMinTailClusters runs above the base level: too little history for a tail yet.
        }
        scales[s].from_maximum = allowed == 0;
        if (std::isfinite(learnt_threshold)) scales[s].scale = std::max(1.0, learnt_threshold / threshold);
      }
      // The cap, then the step from the factor of the car's route before: neither a noisy history
      // nor an attacker who poisons it can move the threshold far, or fast.
      const auto before = factor_before_route.find(car_kind);
      const double previous = before == factor_before_route.end() ? 1.0 : before->second;
      const double lowest = std::max(1.0, previous / limits.max_step_per_route);
      const double highest = std::min(limits.max_factor, previous * limits.max_step_per_route);
      const double unlimited = scales[s].scale;
      scales[s].scale = std::clamp(unlimited, lowest, std::max(lowest, highest));
      scales[s].capped = unlimited > limits.max_factor && scales[s].scale == limits.max_factor;
      scales[s].step_limited = scales[s].scale != unlimited && !scales[s].capped;
      learnt[key] = scales[s];
    }
    scales[s].alarmed = any_above(segments[s].score, threshold * scales[s].scale);
    last_factor[car_kind] = {routes[s], scales[s].scale};
  }
  return scales;
}

}  // namespace gnssguard
