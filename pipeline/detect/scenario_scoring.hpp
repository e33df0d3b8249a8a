// Scoring spoofed tracks: every detector on every scenario, and what each made of the attack.
#pragma once

#include <string>
#include <vector>

#include "detect/clean_drives.hpp"
#include "detect/external_trace.hpp"
#include "detect/metrics.hpp"

namespace gnssguard {

/// One spoofed track and what every detector made of it.
struct ScenarioRun {
  std::string id;  ///< group name under /scenarios in detect.h5
  std::string name;
  std::string source;     ///< attacks.h5 or the external trace file
  bool external = false;  ///< from a trace, not from attacks.h5
  SpoofedTrack track;
  std::size_t segment = 0;
  std::vector<DetectorOutput> outputs;  ///< one per detector spec
  std::vector<AttackDetection> detections;
  Eigen::VectorXd gnss_step_m;
};

/// Runs every detector on every scenario, in parallel; each result lands in its own slot, so any
/// thread count gives the same result. An exception in any scenario reaches the caller.
void score_scenarios(std::vector<ScenarioRun>& runs, const std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                     const DetectOptions& options);

}  // namespace gnssguard
