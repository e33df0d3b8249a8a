// threshold_learning = "car" on the clean drives: every detector with a designed rate scored on
// every clean segment (those [detect.poisoning] spoofs, spoofed), and its per-segment factors from
// thresholds/car_tail.hpp.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "detection/thresholds/car_tail.hpp"

namespace gnssguard {

struct CleanDrives;
struct DetectOptions;
struct DetectorSpec;

/// [detect] car_tail_max_factor, car_tail_max_step and car_tail_vetting.
CarTailLimits car_tail_limits(const DetectOptions& options);

/// What the rule text (detect.h5's threshold_rule, the console) says of the factors: one per route
/// and kind, their median and maximum, how many fell back to the history's maximum, were capped or
/// step-limited, how many segments alarmed (and so were vetted out), and how many were poisoned.
std::string car_tail_summary(const std::vector<ScoredSegment>& segments,
                             const std::vector<CarTailScale>& scales, const CarTailLimits& limits,
                             std::size_t poisoned);

/// Sets DetectorSpec::score_scale_of_segment of every detector with a designed rate but the
/// paper's, from its scores on every clean drive, and says so in its rule text. With
/// [detect.poisoning], the history segments it draws (before each attacked car's last segment in
/// `attacked_segments`) are scored spoofed.
void learn_car_tails(std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                     const DetectOptions& options, const std::vector<std::size_t>& attacked_segments = {});

}  // namespace gnssguard
