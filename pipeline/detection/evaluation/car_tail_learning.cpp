// Each route scored against the tail of its car's earlier routes: the detectors' runs for it.
#include "detection/evaluation/car_tail_learning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "core/parallel_for.hpp"
#include "detection/evaluation/clean_drives.hpp"
#include "detection/evaluation/detect_stage.hpp"
#include "detection/evaluation/history_poisoning.hpp"
#include "detection/registry/detector_spec.hpp"
#include "detection/thresholds/car_tail.hpp"

namespace gnssguard {

CarTailLimits car_tail_limits(const DetectOptions& options) {
  return {options.thresholds.car_tail_max_factor, options.thresholds.car_tail_max_step,
          options.thresholds.car_tail_vetting};
}

std::string car_tail_summary(const std::vector<ScoredSegment>& segments,
                             const std::vector<CarTailScale>& scales, const CarTailLimits& limits,
                             std::size_t poisoned) {
  // One factor per route and kind (its first segment's); a route falls back, is capped or
  // step-limited where any of its segments is (a short history learns anew at every segment).
  std::map<std::pair<std::string, int>, CarTailScale> routes;
  std::vector<double> factors;
  std::size_t alarmed = 0;
  for (std::size_t s = 0; s < scales.size(); ++s) {
    alarmed += scales[s].alarmed ? 1 : 0;
    const auto [found, first] =
        routes.try_emplace({route_of(segments[s].source), segments[s].kind}, scales[s]);
    if (first) factors.push_back(scales[s].scale);
    CarTailScale& route = found->second;
    route.from_maximum = route.from_maximum || scales[s].from_maximum;
    route.capped = route.capped || scales[s].capped;
    route.step_limited = route.step_limited || scales[s].step_limited;
  }
  std::size_t unfitted = 0, from_maximum = 0, capped = 0, step_limited = 0;
  for (const auto& [route, scale] : routes) {
    unfitted += scale.fitted ? 0 : 1;
    from_maximum += scale.from_maximum ? 1 : 0;
    capped += scale.capped ? 1 : 0;
    step_limited += scale.step_limited ? 1 : 0;
  }
  if (factors.empty()) return {};
  std::sort(factors.begin(), factors.end());
  std::string text = fmt::format(
      "; each route's scores / its car's earlier routes' tail over it (per kind of learning, capped at "
      "{:.3g}, at most x{:.3g} a route): median {:.3g}, max {:.3g}; {} of {} with too little history "
      "for a GPD (their history's own events only); {} of {} routes had a history too short for the "
      "designed rate (under 1 / rate hours) and fell back to its maximum; {} capped, {} step-limited",
      limits.max_factor, limits.max_step_per_route, factors[factors.size() / 2], factors.back(), unfitted,
      factors.size(), from_maximum, factors.size(), capped, step_limited);
  text += limits.vet ? fmt::format("; {} of {} segments alarmed and were left out of later histories",
                                   alarmed, scales.size())
                     : fmt::format("; not vetted: {} of {} segments alarmed and stayed in later histories",
                                   alarmed, scales.size());
  if (poisoned > 0) text += fmt::format("; {} history segments poisoned ([detect.poisoning])", poisoned);
  return text;
}

void learn_car_tails(std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                     const DetectOptions& options, const std::vector<std::size_t>& attacked_segments) {
  const DesignInputs design = validation_design_inputs(drives, options);
  const CarTailLimits limits = car_tail_limits(options);
  const PoisoningOptions& poisoning = options.evaluation.poisoning;
  std::vector<int> poison_of(drives.segments.size(), -1);  // index into `poisoned`, or -1
  std::vector<PoisonedSegment> poisoned;
  if (poisoning.enabled) poisoned = poisoned_segments(drives.segments, attacked_segments, poisoning);
  for (std::size_t p = 0; p < poisoned.size(); ++p) poison_of[poisoned[p].segment] = static_cast<int>(p);
  // Spoofed once here, not once per detector: every detector's history sees the same poisoned drives.
  std::vector<DetectorInput> poisoned_inputs(poisoned.size());
  parallel_for(poisoned.size(),
               [&](std::size_t p) { poisoned_inputs[p] = poisoned_input(drives, poisoned[p], poisoning); });
  for (DetectorSpec& spec : specs) {
    if (spec.row->threshold_setting == ThresholdSetting::published ||
        std::isnan(spec.design.designed_false_alarms_per_hour))
      continue;
    spec.score_scale_of_segment.clear();
    std::vector<ScoredSegment> segments(drives.segments.size());
    parallel_for(drives.segments.size(), [&](std::size_t s) {
      const int poison = poison_of[s];
      const DetectorInput& input =
          poison < 0 ? drives.inputs[s] : poisoned_inputs[static_cast<std::size_t>(poison)];
      const DetectorOutput output = run_on_segment(spec, drives, s, input, options);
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
    const std::vector<CarTailScale> scales =
        car_tail_scales(segments, spec.threshold, design, spec.id, limits);
    for (const CarTailScale& scale : scales) spec.score_scale_of_segment.push_back(scale.scale);
    spec.rule_text += car_tail_summary(segments, scales, limits, poisoned.size());
  }
}

}  // namespace gnssguard
