// Detection over many onsets (attacks.h5 scenarios with `onsets = N`): per base attack, detector
// and condition at the onset, the probability of detecting at all and of catching the attack before
// the fake is caught_before_offset_m off, each with its exact 95 % interval, and the offsets and
// times at detection; and the smallest cross-track drift rate caught at least half the time.
#pragma once

#include <string>
#include <vector>

#include "detection/evaluation/scenario_scoring.hpp"
#include "schema/detect_file.hpp"

namespace gnssguard {

/// The condition label of the rows over every onset of an attack.
inline constexpr const char* kAllConditions = "all";

/// The test car a segment belongs to: the dongle id of its comma2k19-shaped source path (the part
/// of the path component holding '|' before it), or "all" when the path has none.
std::string test_car(const std::string& segment_source);

/// The /onsets record from the drawn runs among `runs` (others are left out); nullopt without
/// any. Rows in order of first appearance of each base attack, then detector, then "all" and the
/// classes with onsets. Caught early: detected before the fake was caught_before_offset_m off
/// (its largest offset before the first alarm below it; a replay caught at its first fix counts). For a
/// no-attack control "detected" is a false alarm after the onset. The smallest drift rate (per detector and
/// test car, over the drift scenarios with a constant cross-track rate): the smallest rate whose caught-early
/// point estimate is >= 0.5, and the smallest whose Clopper-Pearson lower bound is; NaN when none is.
/// `segment_sources` names the segment of each run's index (align.h5's source paths).
std::optional<OnsetSummaryRecord> summarise_onsets(const std::vector<ScenarioRun>& runs,
                                                   const std::vector<std::string>& detector_ids,
                                                   const std::vector<std::string>& segment_sources,
                                                   double caught_before_offset_m);

/// A compact console summary: per base attack and detector, caught early k/n with its interval and
/// detected k/n; then the smallest drift rates. Empty without /onsets.
std::string onset_summary_lines(const DetectResult& result);

}  // namespace gnssguard
