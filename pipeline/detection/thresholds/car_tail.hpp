// Thresholds that learn the car's own tail: a threshold designed on another car's validation (or
// in closed form after a minute of per-drive noise learning) holds only as far as that null is this
// car's, and on the transfer car the tails of every sigma-scored detector are heavier than their
// null (docs/detection.md, "Transfer"). With [detect] threshold_learning = "car", each route of a
// car is scored against the tail of that car's earlier driving of the same kind: its scores are
// divided by the factor (never below 1) by which the threshold learnt there exceeds the designed
// one. That threshold is the higher of a GPD's for the designed rate and the lowest one at which the
// history holds no more alarm events than leave the designed rate at or above their upper 95 %
// Poisson bound (with under ~3 h of history: its largest score). Every threshold stays set on
// driving before the one it judges; a car's first segment, which has no history, keeps the design.
// The factors from scores; running the detectors for them: evaluation/car_tail_learning.hpp.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "detection/thresholds/designed_threshold.hpp"

namespace gnssguard {

/// The route a segment folder belongs to: its source path without the final "/<segment number>".
std::string route_of(const std::string& source);

/// The car a segment folder belongs to: comma2k19's dongle id, the route folder's name up to '|'
/// ("<chunk>/<dongle>|<time>/<segment>"); the route itself where there is no '|'.
std::string car_of(const std::string& source);

/// The most alarm events `hours` of clean history may hold for `rate_per_hour` to be at or above
/// their exact upper 95 % Poisson bound (0 when even none would not bound it).
std::size_t events_bounded_by(double rate_per_hour, double hours);

/// One segment's clean scores for the car's tail: its scores (NaN where not scored) and the hours scored.
struct ScoredSegment {
  std::string source;
  /// How its drive's noise was learnt: segments of different kinds (a route's first segment on its
  /// own first stretch, its second on one segment, the rest on two or more) have different tails,
  /// so each is scored against its own kind's history.
  int kind = 0;
  Eigen::VectorXd score;
  double hours = 0.0;
};

/// A segment's factor and what it was learnt from.
struct CarTailScale {
  double scale = 1.0;          ///< what the segment's scores are divided by (>= 1)
  double history_hours = 0.0;  ///< the scored hours of the car's history it was learnt on
  bool fitted = false;         ///< whether the history had the runs for a GPD (else its own events alone)
};

/// Per segment, in drive order (segments sorted by route, routes of a car in time order): its
/// factor, from the car's segments of its kind in earlier routes (one factor per route and kind),
/// or while those hold under 2 h, from all its car's segments of its kind before it. `design`
/// gives the rate, the fix rate and the tail's base percentile; `threshold` is the designed one.
std::vector<CarTailScale> car_tail_scales(const std::vector<ScoredSegment>& segments, double threshold,
                                          const DesignInputs& design, const std::string& detector);

}  // namespace gnssguard
