// The clean drives detect calibrates and counts false alarms on: align.h5's segments with the LSTM's
// step prediction at every fix, label.h5's split of each segment, and the motion model's constants.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "detection/evaluation/fix_range.hpp"
#include "detection/evaluation/metrics.hpp"
#include "detection/evaluation/route_runs.hpp"
#include "detection/noise/drive_calibration.hpp"
#include "detection/registry/detector_spec.hpp"
#include "detection/thresholds/car_tail.hpp"  // route_of
#include "detection/thresholds/designed_threshold.hpp"
#include "label/label.hpp"
#include "schema/aligned_segment.hpp"
#include "schema/model_file.hpp"

namespace gnssguard {

struct DetectOptions;

/// Everything the detectors need about the clean drives: predictions, detector inputs, the split
/// ranges and the motion-model constants, and gamma's prediction-error term.
struct CleanDrives {
  std::vector<AlignedSegment> segments;
  std::vector<std::vector<FixRange>> ranges;  ///< [segment][split]
  std::vector<Eigen::VectorXd> predicted;     ///< LSTM step per fix of each segment
  std::vector<DetectorInput> inputs;          ///< the clean fixes with their sensors
  MotionOptions motion;
  double gamma_term_m = 0.0;
  /// With [detect] noise_learning = "drive": what each segment learnt on the segment before it in
  /// its route, and for each segment the index of that entry, or -1 for a route's first segment
  /// (which learns on its own first fixes, clean or spoofed) and without per-drive learning.
  std::vector<DriveCalibration> route_calibrations;
  std::vector<int> route_calibration_of;
  /// With [detect] monitor_continuity = "route": the monitor's runs through the routes, per split
  /// (route_runs.hpp); empty otherwise.
  std::vector<RouteRuns> monitor_runs;
  /// What segment `s`'s drive learnt before it began; nullptr when it learns on its own fixes.
  const DriveCalibration* learnt_before(std::size_t s) const;
};

/// A detector's scores on the clean test fixes of every segment that has some.
struct CleanTestRun {
  std::vector<std::vector<std::uint8_t>> alarms;
  std::vector<CleanScores> scores;          ///< with each stretch's duration
  std::vector<Eigen::VectorXd> speeds_mps;  ///< CAN speed at each of those fixes
  double hours() const;
};

/// The residual range of each split in each segment ([segment][split]) from label.h5's (segment,
/// fix_index, split): a step's residual is stored at the fix that ends it, so a split whose labelled
/// fixes are first..last owns the residuals at first+1..last+1, and none of a neighbouring split's.
std::vector<std::vector<FixRange>> split_ranges(const LabelSet& labels, std::size_t segment_count);

/// The clean drives with predictions from `trained`; `manifest_file` names the feature settings in errors.
CleanDrives make_clean_drives(const TrainedModel& trained, std::vector<AlignedSegment> segments,
                              const LabelSet& labels, double gamma_term_m, const DetectOptions& options,
                              const std::string& manifest_file);

/// The seconds of `range` of `segment` a detector scored: from the fix before its first scored
/// residual to its last, none of the learning stretch before `first_scored_fix`.
double scored_seconds(const AlignedSegment& segment, const FixRange& range, Eigen::Index first_scored_fix);

/// The clean validation driving a design reads: the designed rate, the tail's base percentile, its
/// hours and its fix rate (3600 / median dt); no scores.
DesignInputs validation_design_inputs(const CleanDrives& drives, const DetectOptions& options);

/// Sets every threshold (and CUSUM's drift k) from the detector's scores on the clean validation fixes.
void calibrate_on_validation(std::vector<DetectorSpec>& specs, const CleanDrives& drives,
                             const DetectOptions& options);

/// Runs one detector on clean drive segment `segment` with `input` (its clean or spoofed fixes): with
/// what its drive learnt before it, and its scores divided by DetectorSpec::score_scale_of_segment.
DetectorOutput run_on_segment(const DetectorSpec& spec, const CleanDrives& drives, std::size_t segment,
                              const DetectorInput& input, const DetectOptions& options);

/// Whether `spec` runs through routes rather than segments: the monitor with monitor_continuity = "route".
bool runs_through_routes(const DetectorSpec& spec, const DetectOptions& options);

/// One detector through the clean segments `run` (one route's, in time order) as one drive, its
/// output cut back into one per segment, each scaled as run_on_segment scales it; the learning
/// stretch (first_scored_fix) is then the first segment's only.
std::vector<DetectorOutput> run_through_route(const DetectorSpec& spec, const CleanDrives& drives,
                                              const std::vector<std::size_t>& run,
                                              const DetectOptions& options);

/// run_on_segment for an attacked segment `segment` (`input`: its spoofed fixes). A detector that
/// runs through routes is warmed on the clean test segments of its run before this one, so that the
/// attack meets the monitor as the car has it in mid-drive; without such segments, run_on_segment.
DetectorOutput run_on_attacked_segment(const DetectorSpec& spec, const CleanDrives& drives,
                                       std::size_t segment, const DetectorInput& input,
                                       const DetectOptions& options);

CleanTestRun run_on_clean_test(const DetectorSpec& spec, const CleanDrives& drives,
                               const DetectOptions& options);

/// Seconds per fix of each detector: its total time over all clean drives / their fixes, measured
/// serially so the two threads do not disturb each other.
std::vector<double> detector_seconds_per_fix(const std::vector<DetectorSpec>& specs,
                                             const CleanDrives& drives, const DetectOptions& options);

}  // namespace gnssguard
