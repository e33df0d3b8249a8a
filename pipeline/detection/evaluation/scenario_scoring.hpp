// Scoring spoofed tracks: every detector on every scenario, and what each made of the attack.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "detection/evaluation/clean_drives.hpp"
#include "detection/evaluation/metrics.hpp"
#include "detection/tracks/external_trace.hpp"

namespace gnssguard {

/// One spoofed track and what every detector made of it.
struct ScenarioRun {
  std::string id;  ///< group name under /scenarios in detect.h5
  std::string name;
  std::string source;     ///< attacks.h5 or the external trace file
  bool external = false;  ///< from a trace, not from attacks.h5
  bool control = false;   ///< no attack at all (is_no_attack_control): alarms on it are false alarms
  SpoofedTrack track;
  std::size_t segment = 0;
  std::vector<DetectorOutput> outputs;  ///< one per detector spec
  std::vector<AttackDetection> detections;
  Eigen::VectorXd gnss_step_m;
  std::optional<OnsetDrawInfo> drawn;  ///< a draw of a scenario with many onsets
};

/// Whether a track is a no-attack control: every attacked fix within 1 mm of the true fix (a jump of
/// 0 m, or no attacked fix at all). Such a track is clean driving, so it can only raise false alarms.
bool is_no_attack_control(const SpoofedTrack& track, const AlignedSegment& segment);

/// Runs every detector on every scenario, in parallel; each result lands in its own slot, so any
/// thread count gives the same result. An exception in any scenario reaches the caller.
void score_scenarios(std::vector<ScenarioRun>& runs, const std::vector<DetectorSpec>& specs,
                     const CleanDrives& drives, const DetectOptions& options);

}  // namespace gnssguard
