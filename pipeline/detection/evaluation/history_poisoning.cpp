// Which of a car's earlier drives an attacker spoofs, and their spoofed detector inputs.
#include "detection/evaluation/history_poisoning.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>

#include "attack/scenario.hpp"
#include "detection/evaluation/clean_drives.hpp"
#include "detection/registry/detect_options.hpp"
#include "detection/thresholds/car_tail.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard {

std::vector<PoisonedSegment> poisoned_segments(const std::vector<AlignedSegment>& segments,
                                               const std::vector<std::size_t>& attacked_segments,
                                               const PoisoningOptions& poisoning) {
  std::map<std::string, std::size_t> last_attacked;  // per car
  const std::set<std::size_t> attacked(attacked_segments.begin(), attacked_segments.end());
  for (const std::size_t s : attacked) {
    if (s >= segments.size()) continue;
    std::size_t& last = last_attacked[car_of(segments[s].source)];
    last = std::max(last, s);
  }
  std::vector<std::size_t> candidates;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const auto car = last_attacked.find(car_of(segments[s].source));
    const AlignedSegment& segment = segments[s];
    const bool long_enough =
        segment.fix_count() >= 2 &&
        segment.t_boot_s[segment.fix_count() - 1] - segment.t_boot_s[0] > poisoning.onset_s;
    if (car != last_attacked.end() && s < car->second && !attacked.contains(s) && long_enough)
      candidates.push_back(s);
  }
  std::mt19937_64 random(poisoning.seed);
  std::shuffle(candidates.begin(), candidates.end(), random);
  const auto count =
      candidates.empty()
          ? std::size_t{0}
          : std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(
                                         poisoning.fraction * static_cast<double>(candidates.size()))));
  candidates.resize(std::min(count, candidates.size()));
  std::sort(candidates.begin(), candidates.end());
  std::uniform_real_distribution<double> rate(poisoning.drift_min_mps, poisoning.drift_max_mps);
  std::vector<PoisonedSegment> poisoned;
  for (const std::size_t s : candidates) poisoned.push_back({s, rate(random)});
  return poisoned;
}

DetectorInput poisoned_input(const CleanDrives& drives, const PoisonedSegment& poisoned,
                             const PoisoningOptions& poisoning) {
  const AlignedSegment& segment = drives.segments[poisoned.segment];
  ScenarioSpec spec;
  spec.name = "history_poisoning";
  spec.segment = poisoned.segment;
  spec.onset_s = poisoning.onset_s;
  DriftParameters drift;
  drift.rate_mps = poisoned.drift_rate_mps;
  drift.direction = DriftDirection::across;
  spec.parameters = drift;
  const SpoofedTrack track = inject_attack(segment, spec, nullptr);
  return make_detector_input(segment, track.lat_deg, track.lon_deg, drives.predicted[poisoned.segment]);
}

}  // namespace gnssguard
