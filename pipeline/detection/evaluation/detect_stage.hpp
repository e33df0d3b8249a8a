// The detect stage: model.h5 + evaluate.h5 + attacks.h5 + align.h5 + label.h5 -> detect.h5.
// Runs every detector on every attack scenario and on the clean held-out drives: thresholds are
// calibrated on the validation split's clean fixes, false alarms counted on the test split's.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/provenance.hpp"
#include "detection/registry/detect_options.hpp"

namespace gnssguard {

struct DetectInputs {
  std::filesystem::path model, evaluate;
  std::filesystem::path attacks;  ///< may be empty when external traces are given
  std::filesystem::path align, label;
};

/// Throws ConfigError when there is nothing to score (no attacks.h5 and no trace).
void run_detect(const DetectInputs& inputs, const std::filesystem::path& output, const DetectOptions& options,
                const Provenance& provenance, const std::string& manifest_file);

}  // namespace gnssguard
