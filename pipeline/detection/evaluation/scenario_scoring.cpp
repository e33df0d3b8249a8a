// Every detector on every spoofed track, one scenario per thread.
#include "detection/evaluation/scenario_scoring.hpp"

#include "core/parallel_for.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {

bool is_no_attack_control(const SpoofedTrack& track, const AlignedSegment& segment) {
  constexpr double kSameFixM = 1e-3;  // far below any receiver's noise: rounding, not an attack
  for (std::size_t i = 0; i < track.attacked.size(); ++i) {
    if (!track.attacked[i]) continue;
    const auto fix = static_cast<Eigen::Index>(i);
    if (haversine_distance_m(segment.lat_deg[fix], segment.lon_deg[fix], track.lat_deg[fix],
                             track.lon_deg[fix]) > kSameFixM)
      return false;
  }
  return true;
}

void score_scenarios(std::vector<ScenarioRun>& runs, const std::vector<DetectorSpec>& specs,
                     const CleanDrives& drives, const DetectOptions& options) {
  parallel_for(runs.size(), [&](std::size_t k) {
    ScenarioRun& run = runs[k];
    const AlignedSegment& segment = drives.segments[run.segment];
    const DetectorInput input =
        make_detector_input(segment, run.track.lat_deg, run.track.lon_deg, drives.predicted[run.segment]);
    run.gnss_step_m = input.gnss_step_m;
    run.control = is_no_attack_control(run.track, segment);
    for (const DetectorSpec& spec : specs) {
      run.outputs.push_back(run_on_attacked_segment(spec, drives, run.segment, input, options));
      run.detections.push_back(score_attack(segment.t_boot_s, segment.lat_deg, segment.lon_deg, run.track,
                                            run.outputs.back().alarm));
    }
  });
}

}  // namespace gnssguard
