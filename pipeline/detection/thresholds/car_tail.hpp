// Thresholds that learn the car's own tail: a threshold designed on another car's validation (or
// in closed form after a minute of per-drive noise learning) holds only as far as that null is this
// car's, and on the transfer car the tails of every sigma-scored detector are heavier than their
// null (docs/detection.md, "Transfer"). With [detect] threshold_learning = "car", each route of a
// car is scored against the tail of that car's earlier driving of the same kind: its scores are
// divided by the factor (never below 1) by which the threshold learnt there exceeds the designed
// one. That threshold is the higher of a GPD's for the designed rate and the lowest one at which the
// history holds no more alarm events than the designed rate gives in its hours (under 1 / rate
// hours: its largest score, which the factor says). A deployment cannot know its history is clean,
// so the history leaves out every segment the detector alarmed on when it was scored, the factor
// is capped and moves from one route to the next by at most a set ratio (CarTailLimits). Every
// threshold stays set on driving before the one it judges; a car's first segment keeps the design.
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

/// The most alarm events `hours` of history may hold at `rate_per_hour`: floor(rate x hours), the
/// designed rate itself, not a fraction of it (0 under 1 / rate hours).
std::size_t events_held_to(double rate_per_hour, double hours);

/// What keeps a learnt factor usable where the history may not be clean ([detect] car_tail_*).
struct CarTailLimits {
  double max_factor = 2.0;          ///< the factor never exceeds this
  double max_step_per_route = 1.1;  ///< nor moves by more than this ratio from the car's route before
  bool vet = true;                  ///< leave every segment that alarmed out of later histories

  /// std::logic_error for a limit under 1 ([detect] checks them first, naming their keys).
  void check() const;
};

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
  /// The history (under 1 / rate hours) may hold no event at the rate: its own-events bound is its
  /// largest score, a fallback that does not support the designed rate (a GPD may still be higher).
  bool from_maximum = false;
  bool capped = false;        ///< the learnt factor was above CarTailLimits::max_factor
  bool step_limited = false;  ///< it moved further than max_step_per_route allowed from the route before
  /// This segment alarmed at the threshold it was scored with (designed x scale): vetted out of later
  /// histories.
  bool alarmed = false;
  std::size_t vetted_out = 0;  ///< the car's segments of its kind left out of this history for alarming
};

/// Per segment, in drive order (segments sorted by route, routes of a car in time order): its
/// factor, from the car's segments of its kind in earlier routes (one factor per route and kind),
/// or while those hold under 2 h, from all its car's segments of its kind before it; with
/// `limits.vet`, none that alarmed. `design` gives the rate, the fix rate and the tail's base
/// percentile; `threshold` is the designed one.
std::vector<CarTailScale> car_tail_scales(const std::vector<ScoredSegment>& segments, double threshold,
                                          const DesignInputs& design, const std::string& detector,
                                          const CarTailLimits& limits = {});

}  // namespace gnssguard
