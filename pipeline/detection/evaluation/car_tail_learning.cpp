// Each route scored against the tail of its car's earlier routes: the detectors' runs for it.
#include "detection/evaluation/car_tail_learning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "core/parallel_for.hpp"
#include "detection/evaluation/clean_drives.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "detection/registry/detector_spec.hpp"
#include "detection/thresholds/car_tail.hpp"

namespace gnssguard {

void learn_car_tails(std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                     const DetectOptions& options) {
  const DesignInputs design = validation_design_inputs(drives, options);
  for (DetectorSpec& spec : specs) {
    if (spec.row->threshold_setting == ThresholdSetting::published ||
        std::isnan(spec.design.designed_false_alarms_per_hour))
      continue;
    spec.score_scale_of_segment.clear();
    std::vector<ScoredSegment> segments(drives.segments.size());
    parallel_for(drives.segments.size(), [&](std::size_t s) {
      const DetectorOutput output = run_on_segment(spec, drives, s, drives.inputs[s], options);
      const AlignedSegment& segment = drives.segments[s];
      // A route's first segment learns its noise on its own first 30 s, its second on one segment,
      // the others on two or more, and their tails differ (docs/detection.md, "Thresholds that
      // learn the car's tail").
      std::size_t position = 0;
      while (position < s && route_of(drives.segments[s - position - 1].source) == route_of(segment.source))
        ++position;
      const int kind = static_cast<int>(std::min<std::size_t>(position, 2));
      segments[s] = {segment.source, kind, output.score,
                     scored_seconds(segment, {0, segment.fix_count()}, output.first_scored_fix) / 3600.0};
    });
    const std::vector<CarTailScale> scales = car_tail_scales(segments, spec.threshold, design, spec.id);
    std::vector<double> factors;
    std::size_t unfitted = 0;
    std::set<std::pair<std::string, int>> seen;  // one factor per route and kind
    for (std::size_t s = 0; s < scales.size(); ++s) {
      spec.score_scale_of_segment.push_back(scales[s].scale);
      if (!seen.emplace(route_of(segments[s].source), segments[s].kind).second) continue;
      factors.push_back(scales[s].scale);
      if (!scales[s].fitted) ++unfitted;
    }
    std::sort(factors.begin(), factors.end());
    if (!factors.empty()) {
      spec.rule_text += fmt::format(
          "; each route's scores / its car's earlier routes' tail over it (per kind of learning): median "
          "{:.3g}, "
          "max {:.3g}; {} of {} with too little history for a GPD (their history's own events only)",
          factors[factors.size() / 2], factors.back(), unfitted, factors.size());
    }
  }
}

}  // namespace gnssguard
