// threshold_learning = "car" on the clean drives: every detector with a designed rate scored on
// every clean segment, and its per-segment factors from thresholds/car_tail.hpp.
#pragma once

#include <vector>

namespace gnssguard {

struct CleanDrives;
struct DetectOptions;
struct DetectorSpec;

/// Sets DetectorSpec::score_scale_of_segment of every detector with a designed rate but the
/// paper's, from its scores on every clean drive, and says so in its rule text.
void learn_car_tails(std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                     const DetectOptions& options);

}  // namespace gnssguard
