// Thresholds that learn the car's own tail: a threshold designed on another car's validation (or
// in closed form after a minute of per-drive noise learning) holds only as far as that null is this
// car's, and on the transfer car the tails of every sigma-scored detector are heavier than their
// null (docs/detection.md, "Transfer"). With [detect] threshold_learning = "car", each route of a
// car is scored against the tail of that car's earlier routes: its scores are divided by the factor
// (never below 1) by which the threshold a GPD fitted to the car's earlier clean scores gives for
// the designed rate exceeds the designed threshold. Every threshold stays set on driving before the
// one it judges; the car's first route, which has no history, keeps the design.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "detect/designed_threshold.hpp"

namespace gnssguard {

struct CleanDrives;
struct DetectOptions;
struct DetectorSpec;

/// The car a segment folder belongs to: comma2k19's dongle id, the route folder's name up to '|'
/// ("<chunk>/<dongle>|<time>/<segment>"); the route itself where there is no '|'.
std::string car_of(const std::string& source);

/// One segment's clean scores for the car's tail: its scores (NaN where not scored) and the hours scored.
struct ScoredSegment {
  std::string source;
  /// How its drive's noise was learnt: segments of different kinds (a route's first segment on its
  /// own first stretch, a later one on the segments before it) have different tails, so each is
  /// scored against its own kind's history.
  int kind = 0;
  Eigen::VectorXd score;
  double hours = 0.0;
};

/// What a route's factor was learnt from.
struct CarTailScale {
  double scale = 1.0;             ///< what the route's scores are divided by (>= 1)
  double history_hours = 0.0;     ///< the car's earlier routes' scored hours
  bool fitted = false;            ///< false: too little history for a tail (scale 1)
};

/// Per segment, in drive order (segments sorted by route, routes of a car in time order): the
/// factor of its route, from the car's segments in earlier routes. `design` gives the rate, the
/// fix rate and the tail's base percentile; `threshold` is the detector's designed threshold.
std::vector<CarTailScale> car_tail_scales(const std::vector<ScoredSegment>& segments, double threshold, const DesignInputs& design,
                                          const std::string& detector);

/// Sets DetectorSpec::score_scale_of_segment of every detector with a designed rate but the
/// paper's, from its scores on every clean drive, and says so in its rule text.
void learn_car_tails(std::vector<DetectorSpec>& specs, const CleanDrives& drives, const DetectOptions& options);

}  // namespace gnssguard
