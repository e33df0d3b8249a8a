// detect's console tables of false-alarm rates: every rate with the clean hours it was measured
// over, its alarm events and its exact 95 % Poisson upper bound, beside the designed rate.
#pragma once

#include <string>

#include "schema/detect_file.hpp"

namespace gnssguard {

/// One line per detector: threshold, designed rate, clean test events, hours, rate and upper95.
std::string clean_false_alarm_lines(const DetectResult& result);

/// One line per (detector, budget) of /equal_far: threshold, achieved rate and upper95, detections.
/// Empty without /equal_far.
std::string equal_false_alarm_lines(const DetectResult& result);

}  // namespace gnssguard
