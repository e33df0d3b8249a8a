// detect's computation as a function: the clean drives, the model, gamma's term and the spoofed
// tracks in, detect.h5's content (DetectResult) out. run_detect reads the inputs, calls it and
// hands the result to write_detect_file.
#pragma once

#include <string>
#include <vector>

#include "detection/tracks/external_trace.hpp"
#include "label/label.hpp"
#include "schema/aligned_segment.hpp"
#include "schema/detect_file.hpp"
#include "schema/model_file.hpp"

namespace gnssguard {

struct DetectOptions;

/// A spoofed track to score, with the group name it gets in detect.h5.
struct DetectionTrack {
  std::string id;
  bool external = false;
  ScenarioTrack track;
};

struct DetectionInputs {
  TrainedModel trained;
  std::vector<AlignedSegment> segments;  ///< align.h5
  LabelSet labels;                       ///< label.h5: which fixes are validation and test
  double prediction_error_term_m = 0.0;  ///< evaluate.h5's threshold term for the paper's gamma
  double lstm_step_us_median = 0.0;      ///< evaluate.h5's per-step prediction latency
  std::vector<DetectionTrack> tracks;    ///< attacks.h5's scenarios, then the external traces
  std::string manifest_file;             ///< named in feature errors
};

/// Calibrates every detector on the clean validation fixes, scores every track, counts false
/// alarms on the clean test fixes, and compares the detectors at equal false-alarm budgets.
/// ConfigError when there is no track. Takes the inputs by value: the clean drives take over their
/// segments instead of copying them (move them in when they are not needed afterwards).
DetectResult compute_detection(DetectionInputs inputs, const DetectOptions& options);

}  // namespace gnssguard
