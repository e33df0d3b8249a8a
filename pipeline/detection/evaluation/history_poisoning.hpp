// [detect.poisoning]: an attacker who spoofs small cross-track drifts on some of a car's earlier
// drives, so that the threshold the car tail learns there rises and a later attack goes unseen.
// The drifts are the attack-inject stage's (attack/scenario.hpp inject_attack) and reach only the
// car tail's history: the clean false alarms and the attack scenarios are scored on the drives as
// they are, with the factors learnt on the poisoned history. The noise a later segment learns on
// the segment before it (noise_learning = "drive") stays the clean one's: a poisoned route's first
// segment learns on its own spoofed first stretch, the others on the clean drive before them.
#pragma once

#include <cstddef>
#include <vector>

#include "detection/signals/detector_io.hpp"

namespace gnssguard {

struct AlignedSegment;
struct CleanDrives;
struct PoisoningOptions;

/// One poisoned segment: its index among the clean drives and the drift it carries.
struct PoisonedSegment {
  std::size_t segment = 0;
  double drift_rate_mps = 0.0;
};

/// The segments poisoning spoofs: round(fraction x candidates) of the candidates (at least one when
/// there are any), drawn with `poisoning.seed`, in segment order, each with its rate drawn in
/// [drift_min_mps, drift_max_mps]. The candidates are the segments of every car with an attacked
/// segment in `attacked_segments` that come before that car's last attacked one, the attacked ones
/// excepted, and that are long enough for the onset.
std::vector<PoisonedSegment> poisoned_segments(const std::vector<AlignedSegment>& segments,
                                               const std::vector<std::size_t>& attacked_segments,
                                               const PoisoningOptions& poisoning);

/// The detector input of `poisoned`'s segment with its cross-track drift from poisoning.onset_s on.
DetectorInput poisoned_input(const CleanDrives& drives, const PoisonedSegment& poisoned,
                             const PoisoningOptions& poisoning);

}  // namespace gnssguard
