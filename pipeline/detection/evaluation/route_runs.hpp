// Which segments one monitor runs through in order with [detect] monitor_continuity = "route": a
// route's segments of one split, as a car that drives for hours runs its monitor, and where it restarts.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "detection/evaluation/fix_range.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard {

/// A monitor carried across a longer gap between two segments' fixes (boot clock) would coast on
/// dead reckoning through it; a car that was parked or lost power starts a new one.
inline constexpr double kMaxRouteGapS = 5.0;

/// The runs of one split: each a route's segments in time order that one monitor runs through.
struct RouteRuns {
  std::vector<std::vector<std::size_t>> runs;
  /// Runs that begin after an earlier run of their route: the segment before was more than
  /// kMaxRouteGapS earlier, did not end before it began, or had other sensors (gyro, wheel speeds).
  std::size_t restarts = 0;
  std::size_t segment_count() const;
  /// The index of the run that holds `segment`, or -1.
  int run_of(std::size_t segment) const;
};

/// The runs over the segments with fixes in `split` ([segment][split] `ranges`, sorted by route then
/// segment number, as align writes them; route_of).
RouteRuns route_runs(const std::vector<AlignedSegment>& segments,
                     const std::vector<std::vector<FixRange>>& ranges, std::size_t split,
                     double max_gap_s = kMaxRouteGapS);

/// One console line on the runs of the test split: runs, segments, routes, restarts.
std::string route_runs_line(const RouteRuns& runs, const std::vector<AlignedSegment>& segments);

}  // namespace gnssguard
