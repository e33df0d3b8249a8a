// Planning the monitor's runs through routes.
#include "detection/evaluation/route_runs.hpp"

#include <fmt/format.h>

#include <set>

#include "detection/thresholds/car_tail.hpp"

namespace gnssguard {
namespace {

/// Whether one monitor can run on from `before`'s last fix into `after`'s first.
bool continues(const AlignedSegment& before, const AlignedSegment& after, double max_gap_s) {
  if (before.fix_count() == 0 || after.fix_count() == 0) return false;
  if (route_of(before.source) != route_of(after.source)) return false;
  if (before.has_gyro() != after.has_gyro() ||
      before.has_rear_wheel_speeds() != after.has_rear_wheel_speeds())
    return false;
  // Both clocks: the boot clock orders the segments, the GNSS clock times the step between them.
  const double boot_gap_s = after.t_boot_s[0] - before.t_boot_s[before.fix_count() - 1];
  const double gnss_gap_s = after.t_utc_s[0] - before.t_utc_s[before.fix_count() - 1];
  return boot_gap_s > 0.0 && boot_gap_s <= max_gap_s && gnss_gap_s > 0.0 && gnss_gap_s <= max_gap_s;
}

}  // namespace

std::size_t RouteRuns::segment_count() const {
  std::size_t count = 0;
  for (const auto& run : runs) count += run.size();
  return count;
}

int RouteRuns::run_of(std::size_t segment) const {
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (const std::size_t s : runs[r]) {
      if (s == segment) return static_cast<int>(r);
    }
  }
  return -1;
}

RouteRuns route_runs(const std::vector<AlignedSegment>& segments,
                     const std::vector<std::vector<FixRange>>& ranges, std::size_t split, double max_gap_s) {
  RouteRuns plan;
  std::string route;  // of the latest run
  for (std::size_t s = 0; s < segments.size(); ++s) {
    if (s >= ranges.size() || ranges[s][split].empty()) continue;
    if (!plan.runs.empty() && continues(segments[plan.runs.back().back()], segments[s], max_gap_s)) {
      plan.runs.back().push_back(s);
      continue;
    }
    const std::string this_route = route_of(segments[s].source);
    if (!plan.runs.empty() && this_route == route) ++plan.restarts;
    route = this_route;
    plan.runs.push_back({s});
  }
  return plan;
}

std::string route_runs_line(const RouteRuns& runs, const std::vector<AlignedSegment>& segments) {
  std::set<std::string> routes;
  for (const auto& run : runs.runs) {
    for (const std::size_t s : run) routes.insert(route_of(segments[s].source));
  }
  return fmt::format(
      "detect: monitor_continuity = \"route\": {} clean test segments of {} routes in {} monitor runs, {} "
      "restarts (a gap over {} s, a segment out of order or with other sensors)\n",
      runs.segment_count(), routes.size(), runs.runs.size(), runs.restarts, kMaxRouteGapS);
}

}  // namespace gnssguard
