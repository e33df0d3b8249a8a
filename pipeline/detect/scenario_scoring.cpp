// Every detector on every spoofed track, one scenario per thread.
#include "detect/scenario_scoring.hpp"

#include "core/parallel_for.hpp"

namespace gnssguard {

void score_scenarios(std::vector<ScenarioRun>& runs, const std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                     const DetectOptions& options) {
  parallel_for(runs.size(), [&](std::size_t k) {
    ScenarioRun& run = runs[k];
    const AlignedSegment& segment = drives.segments[run.segment];
    const DetectorInput input = make_detector_input(segment, run.track.lat_deg, run.track.lon_deg, drives.predicted[run.segment]);
    run.gnss_step_m = input.gnss_step_m;
    for (const DetectorSpec& spec : specs) {
      run.outputs.push_back(run_detector(spec, input, options, drives.motion, drives.gamma_term_m));
      run.detections.push_back(score_attack(segment.t_boot_s, segment.lat_deg, segment.lon_deg, run.track, run.outputs.back().alarm));
    }
  });
}

}  // namespace gnssguard
